"""Every real day deployed, and every evaluation of the policy, as table rows; the files and
result keys a controller reports them in.

The logs live inside the controller's checkpointed state, so a run resumed from a checkpoint
continues its tables exactly where the checkpoint left them: no day lost, none counted twice.
Rows are built from the env's `info` (docs/simulator.md): the figures are never recomputed here.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    import pandas as pd

# Columns of DIR/days.parquet and of DIR/evals.parquet (the README documents them).
DAY_COLUMNS = ("day", "iteration", "points", "cost_usd", "energy_kwh", "co2_kg", "reward", "penalty")
# The tables and counts inside each checkpoint (and, once a run ends, in its folder).
DAYS_FILE, EVALS_FILE, COUNTS_FILE = "days.parquet", "evals.parquet", "office_counts.json"
# Result keys of the suite (beside RLlib's): real days deployed and simulated days trained on.
REAL_DAYS = "real_days"
SIMULATED_DAYS = "simulated_days"
PLANNING_DAYS = "planning_days"  # the planning model's days (part of simulated_days)
EVAL_COST = "eval_cost_usd_per_day"  # the last evaluation's $/day
DEPLOYED_COST = "deployed_cost_usd_per_day"  # this iteration's real days' mean $/day


class RowLog:
    """Append-only columns; `day` numbers real days from 0 in the order they were deployed."""

    def __init__(self, columns: tuple[str, ...]) -> None:
        self.columns = columns
        self._rows: dict[str, list[Any]] = {c: [] for c in columns}

    def __len__(self) -> int:
        return len(self._rows[self.columns[0]])

    def append(self, **row: Any) -> None:
        if set(row) != set(self.columns):
            raise KeyError(f"row needs exactly {self.columns} (got {sorted(row)})")
        for c in self.columns:
            self._rows[c].append(row[c])

    def frame(self) -> pd.DataFrame:
        import pandas as pd  # here: a controller's day-by-day work (the advisor's command) needs no pandas

        df = pd.DataFrame({c: self._rows[c] for c in self.columns})
        if len(df):
            df["points"] = [np.asarray(p, np.float64) for p in df["points"]]
        return df

    def write(self, path: Path) -> None:
        frame = self.frame()
        frame["points"] = [list(map(float, p)) for p in frame["points"]]
        frame.to_parquet(path, index=False)

    def get_state(self) -> dict[str, list[Any]]:
        return {c: list(v) for c, v in self._rows.items()}

    def set_state(self, state: dict[str, list[Any]]) -> None:
        self._rows = {c: list(state[c]) for c in self.columns}


def day_row(day: int, iteration: int, info: dict[str, Any], reward: float) -> dict[str, Any]:
    """One deployed (or evaluated) day from the env's info."""
    return {
        "day": int(day),
        "iteration": int(iteration),
        "points": np.asarray(info["points"], np.float64).tolist(),
        "cost_usd": float(info["cost_usd"]),
        "energy_kwh": float(info["energy_kwh"]),
        "co2_kg": float(info["co2_kg"]),
        "reward": float(reward),
        "penalty": bool(info["penalty"]),
    }


def write_tables(folder: Path, days: RowLog, evals: RowLog, counts: dict[str, int]) -> None:
    """A checkpoint's tables as they stand, and its counts (real, simulated, planning days and
    the iteration): what `rllib-office report` and a finished run's folder read."""
    folder = Path(folder)
    days.write(folder / DAYS_FILE)
    evals.write(folder / EVALS_FILE)
    (folder / COUNTS_FILE).write_text(json.dumps(counts))
