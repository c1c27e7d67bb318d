"""A sweep's figures from its trials' tables: pure functions of `days.parquet`, seed by seed.

Each trial's deployed cost is its day table's `cost_usd`. DAgger runs' tables begin with the
real days their planning model's data took, billed as TOU (rl/mixing.py: the paper plots
DAgger those days to the right and assumes TOU meanwhile), so their curves and data cost are
shifted by construction; planning-model days are counted apart (`planning_days`). Per trial:
- cost at D days: the trailing mean (the run's window) of the deployed daily cost at real day
  D, in $/yr; None when the run is shorter;
- cumulative regret at D days: the sum of (cost - oracle) over the first D real days ($);
  None when the run is shorter;
- data cost: `scoring.data_cost_days` of that series; converged cost: the mean of its last
  window; regret: converged minus the oracle ($/yr) and the sum of (cost - oracle) ($);
- kg CO2/yr over the last window; real days = the table's length; simulated days, planning
  days and wall time from the summary.
A group (the same controller and parameters, several seeds) is the mean and the standard
error of the mean (sample std / sqrt(n)) of its trials.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from rllib_office.orchestration.scoring import data_cost_days, trailing_mean
from rllib_office.sim.kpi import annual_co2_kg, annual_cost_usd
from rllib_office.sim.scenario import Scenario

COST_AT_DAYS = (100, 250, 1000, 4000, 8000)
REGRET_AT_DAYS = (250, 1000)  # cumulative regret over the first D real days (what a building pays to learn)


@dataclass(frozen=True)
class Trial:
    """One finished trial: its group, summary and tables."""

    group: str
    kind: str
    summary: dict[str, Any]
    days: pd.DataFrame
    evals: pd.DataFrame

    def deployed_cost(self) -> np.ndarray:
        """$/day of every real day deployed."""
        return self.days["cost_usd"].to_numpy(float)


def trial_figures(t: Trial, scenario: Scenario) -> dict[str, float | None]:
    """The figures of one trial (see the module docstring)."""
    w = int(t.summary["window_days"])
    cost = t.deployed_cost()
    oracle_day = float(t.summary["oracle_usd_per_day"])
    trailing = trailing_mean(cost, w)
    out: dict[str, float | None] = {}
    for d in COST_AT_DAYS:
        out[f"usd_per_year_at_{d}"] = float(annual_cost_usd(trailing[d - 1], scenario)) if len(cost) >= d else None
    for d in REGRET_AT_DAYS:
        out[f"cumulative_regret_usd_at_{d}"] = float((cost[:d] - oracle_day).sum()) if len(cost) >= d else None
    dc = data_cost_days(cost, float(t.summary["tou_usd_per_day"]), w)
    converged = float(annual_cost_usd(cost[-w:].mean(), scenario, True)) if len(cost) else None
    kwh = t.days["energy_kwh"].to_numpy(float)
    co2 = float(annual_co2_kg(t.days["co2_kg"].to_numpy()[-w:].mean(), scenario)) if len(cost) else None
    out.update(
        {
            "data_cost_days": None if dc is None else float(dc),
            "converged_usd_per_year": converged,
            "converged_usd_per_day": float(cost[-w:].mean()) if len(cost) else None,
            "converged_kwh_per_day": float(kwh[-w:].mean()) if len(cost) else None,
            "regret_usd_per_year": None if converged is None else converged - float(t.summary["oracle_usd_per_year"]),
            "cumulative_regret_usd": float((cost - oracle_day).sum()),
            "co2_kg_per_year": co2,
            "real_days": float(len(cost)),
            "simulated_days": float(t.summary["simulated_days"]),
            "planning_days": float(t.summary.get("planning_days", 0)),
            "wall_time_s": float(t.summary["wall_time_s"]),
        }
    )
    return out


@dataclass(frozen=True)
class Stat:
    """Mean and standard error over seeds; `missing` trials had no value (e.g. never beat TOU)."""

    mean: float | None
    sem: float | None
    n: int
    missing: int

    @classmethod
    def of(cls, values: list[float | None]) -> Stat:
        have = [v for v in values if v is not None]
        if not have:
            return cls(None, None, 0, len(values))
        sem = float(np.std(have, ddof=1) / math.sqrt(len(have))) if len(have) > 1 else None
        return cls(float(np.mean(have)), sem, len(have), len(values) - len(have))

    def text(self, fmt: str = ",.0f", missing: str = "") -> str:
        """`mean ± sem`; `missing` says what a trial without a value means (e.g. "never")."""
        if self.mean is None:
            return missing if self.missing else ""
        s = format(self.mean, fmt) + (f" ± {format(self.sem, fmt)}" if self.sem else "")  # no spread: no ±
        return s + (f" ({self.missing} of {self.n + self.missing}: {missing or 'none'})" if self.missing else "")


def group_figures(trials: list[Trial], scenario: Scenario) -> dict[str, dict[str, Stat]]:
    """group -> figure -> Stat over the group's trials (in the order groups first appear)."""
    per: dict[str, list[dict[str, float | None]]] = {}
    for t in trials:
        per.setdefault(t.group, []).append(trial_figures(t, scenario))
    return {g: {k: Stat.of([r[k] for r in rows]) for k in rows[0]} for g, rows in per.items()}


def mean_curve(trials: list[Trial], column: str = "deployed") -> pd.DataFrame:
    """Day -> mean and standard error over the trials: of the trailing-mean deployed cost
    ("deployed") or of the deterministic policy's evaluations ("policy"), in $/day."""
    series = []
    for t in trials:
        if column == "deployed":
            w = int(t.summary["window_days"])
            cost = t.deployed_cost()
            s = pd.Series(trailing_mean(cost, w), index=np.arange(1, len(cost) + 1))
        else:
            s = pd.Series(t.evals["cost_usd"].to_numpy(float), index=t.evals["day"].to_numpy())
            s = s[~s.index.duplicated(keep="last")]
        series.append(s)
    frame = pd.concat(series, axis=1)
    n = frame.notna().sum(axis=1)
    sem = frame.std(axis=1, ddof=1) / np.sqrt(n)
    return pd.DataFrame({"mean": frame.mean(axis=1), "sem": sem.where(n > 1), "n": n})
