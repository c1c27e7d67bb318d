"""The evaluation of a controller's policy: deployed on a private copy of the target office,
never counted as data, every `every_days` real days, its bill averaged over `n_days` days.

One rule for SAC (its deterministic policy) and the black-box controllers (their incumbent), so
their evals.parquet compare day for day.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import gymnasium as gym
import numpy as np

from rllib_office.control.tables import DAY_COLUMNS, RowLog, day_row

MEANS = ("cost_usd", "energy_kwh", "co2_kg", "reward")  # averaged over the evaluation's days


class Evaluator:
    """Evaluations of the policy as rows of `log` (one per evaluation, see the module docstring)."""

    def __init__(self, every_days: int, n_days: int) -> None:
        self.every_days = int(every_days)
        self.n_days = int(n_days)
        self.log = RowLog(DAY_COLUMNS)

    def due(self, real_days: int, new_days: int) -> bool:
        """Whether `new_days` more real days (now `real_days`) crossed a multiple of `every_days`;
        the first call always evaluates (day 0's policy has a row)."""
        crossed = real_days // self.every_days != (real_days - new_days) // self.every_days
        return crossed or not len(self.log)

    def evaluate(
        self, env: gym.Env, act: Callable[[Any], np.ndarray], obs: Any, day: int, iteration: int
    ) -> dict[str, Any]:
        """Deploy `act(obs)` for `n_days` days on `env` from `obs`; the row (its means) is logged."""
        rows = []
        for _ in range(self.n_days):
            obs, reward, terminated, truncated, info = env.step(act(obs))
            rows.append(day_row(day, iteration, info, reward))
            if terminated or truncated:
                obs, _ = env.reset()
        mean = {k: float(np.mean([r[k] for r in rows])) for k in MEANS}
        row = {**rows[-1], **mean, "penalty": any(r["penalty"] for r in rows)}
        self.log.append(**row)
        return row
