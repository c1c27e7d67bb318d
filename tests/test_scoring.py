"""The data cost does not hang on float rounding: days that deploy TOU's points are TOU's days,
whatever order their trailing sum took (`scoring.TIE_USD_PER_DAY`)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pandas as pd

from rllib_office.orchestration.scoring import TIE_USD_PER_DAY, data_cost_days
from rllib_office.sim.baselines import all_baselines, tou_action
from rllib_office.sim.env import OfficeEnv

KEPT = Path(__file__).resolve().parents[1] / "docs" / "results" / "future_work"
WINDOW = 100


def _ulp_jitter(cost: np.ndarray, seed: int) -> np.ndarray:
    """Each day's bill moved by at most one ulp either way: what another summation (or another
    machine's rounding) can do to an equal day."""
    step = np.random.default_rng(seed).integers(-1, 2, size=len(cost))
    return np.where(step == 0, cost, np.nextafter(cost, np.where(step > 0, np.inf, -np.inf)))


def _run_that_settles_on_tou() -> tuple[np.ndarray, float]:
    """A real run on officelearn-2021: 60 days of the oracle's points, then TOU's exactly for 240."""
    env = OfficeEnv("officelearn-2021")
    base = all_baselines(env.scenario)
    oracle = np.asarray(base["oracle"].points, float) / env.scenario.points_max * 2 - 1
    env.reset(seed=0)
    bills = []
    for day in range(300):
        action = oracle if day < 60 else tou_action(env.scenario)
        bills.append(env.step(action.astype(np.float32))[4]["cost_usd"])
        env.reset()
    return np.asarray(bills), base["tou"].usd_per_day


def test_a_run_that_ends_deploying_tous_points_never_beats_tou_whatever_the_rounding():
    cost, tou = _run_that_settles_on_tou()
    assert np.all(cost[:60] < tou - 1.0) and np.allclose(cost[60:], tou, rtol=0, atol=1e-9)
    for seed in range(8):
        assert data_cost_days(_ulp_jitter(cost, seed), tou, WINDOW) is None, seed
    # Its last 100 days 3 ties cheaper: k such days bring the window's mean k 3 tie / 100 below
    # TOU, more than one tie from k = 34 on, so it beats TOU from the 234th of its 300 days.
    cheaper = cost.copy()
    cheaper[-WINDOW:] -= 3 * TIE_USD_PER_DAY
    assert data_cost_days(cheaper, tou, WINDOW) == len(cost) - WINDOW + 33


def test_the_kept_run_at_tous_points_has_one_data_cost_for_every_summation():
    """Reverse DAgger SAC screened, seed 1 (docs/results/future_work) deploys TOU's points on about
    98% of days 165-619: exact comparisons gave 619 (pandas' rolling sum), 165 (a cumulative-sum
    difference) or 149 for it; the tie gives 632 for each."""
    (trial,) = KEPT.glob("*experiment=reverse_dagger_sac_screened,seed=1_*")
    cost = pd.read_parquet(trial / "days.parquet")["cost_usd"].to_numpy(float)
    tou = json.loads((trial / "summary.json").read_text())["tou_usd_per_day"]
    assert data_cost_days(cost, tou, WINDOW) == 632
    assert {data_cost_days(_ulp_jitter(cost, seed), tou, WINDOW) for seed in range(8)} == {632}
    # Summed otherwise (a cumulative-sum difference), compared with the same tie: the same day.
    sums = np.concatenate([[0.0], np.cumsum(cost)])
    days = np.arange(1, len(cost) + 1)
    trailing = (sums[days] - sums[np.maximum(days - WINDOW, 0)]) / np.minimum(days, WINDOW)
    assert int(np.flatnonzero(trailing >= tou - TIE_USD_PER_DAY)[-1]) + 1 == 632


def test_without_the_tie_the_kept_run_hangs_on_rounding():
    """What the tie is for: compared exactly, two summations of the kept run disagree."""
    (trial,) = KEPT.glob("*experiment=reverse_dagger_sac_screened,seed=1_*")
    cost = pd.read_parquet(trial / "days.parquet")["cost_usd"].to_numpy(float)
    tou = json.loads((trial / "summary.json").read_text())["tou_usd_per_day"]
    sums = np.concatenate([[0.0], np.cumsum(cost)])
    days = np.arange(1, len(cost) + 1)
    trailing = (sums[days] - sums[np.maximum(days - WINDOW, 0)]) / np.minimum(days, WINDOW)
    rolling = pd.Series(cost).rolling(WINDOW, min_periods=1).mean().to_numpy()
    last = [int(np.flatnonzero(t >= tou)[-1]) + 1 for t in (trailing, rolling)]
    assert last == [165, 619], last


def test_the_dip_is_the_worst_trailing_window_above_the_first_evaluation_within_the_horizon():
    """By hand, window 2: the whole windows of 7, 1, 5, 1, 1, 9 (days 1-5) average 4, 3, 3, 1, 5;
    day 0 alone (7) is no window. Within 5 days the worst is 4 on day 1: 2 above a first
    evaluation of 2; the 5 on day 5 lies past the horizon until it is 6; above 10 nothing rose."""
    from rllib_office.orchestration.scoring import dip

    cost = np.array([7.0, 1.0, 5.0, 1.0, 1.0, 9.0])
    assert dip(cost, 2.0, 2, 5) == (2.0, 1, 4.0)
    assert dip(cost, 2.0, 2, 6) == (3.0, 5, 5.0)
    assert dip(cost, 10.0, 2, 5) == (0.0, 1, 4.0)
