"""The planners' time per day's plan, as the day loop reports it (`plan_ms`, `plan_ms_mean`):
one definition for model_predictive and composite_bo, so their results read the same."""

from __future__ import annotations

import math

import numpy as np

# Result keys (DayLoop adds them to each iteration's result): the last day's plan, and the mean.
PLAN_MS, PLAN_MS_MEAN = "plan_ms", "plan_ms_mean"


def plan_time_metrics(plan_ms: list[float]) -> dict[str, float]:
    """The last plan's and the mean plan's wall milliseconds (NaN before the first plan)."""
    return {
        PLAN_MS: float(plan_ms[-1]) if plan_ms else math.nan,
        PLAN_MS_MEAN: float(np.mean(plan_ms)) if plan_ms else math.nan,
    }
