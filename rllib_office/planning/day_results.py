"""The planners' per-iteration result keys and their time per day's plan (`plan_ms`,
`plan_ms_mean`): one definition for model_predictive, composite_bo and the screened policy, so
their results read the same. Light on purpose (numpy only): the advisor imports it."""

from __future__ import annotations

import math

import numpy as np

# Result keys (DayLoop adds them to each iteration's result): the last day's plan, and the mean.
PLAN_MS, PLAN_MS_MEAN = "plan_ms", "plan_ms_mean"
# The online ensemble's fits and its tracked error ($/day, mean absolute over scored days).
FITS, TRACKED_ERROR = "ensemble_fits", "ensemble_tracked_usd_per_day_mae"
# Days whose plan failed the screen, and days planned at all.
SCREENED_OUT, PLANNED = "screened_out_days", "planned_days"
# model_predictive's probes deployed (its `probe` option).
PROBES = "probe_days"


def plan_time_metrics(plan_ms: list[float]) -> dict[str, float]:
    """The last plan's and the mean plan's wall milliseconds (NaN before the first plan)."""
    return {
        PLAN_MS: float(plan_ms[-1]) if plan_ms else math.nan,
        PLAN_MS_MEAN: float(np.mean(plan_ms)) if plan_ms else math.nan,
    }
