"""The report's figures on a series worked out by hand: every expected value below is a literal.

The series is built so that a trailing mean and the raw cost disagree wherever a figure reads
one of them. Summary: TOU $50/day, oracle $20/day ($15,000/yr), a 4-day window; the scenario's
250 business days and $10,000/yr Social Game. Day index i (0-based), cost in $/day:

    i 0..989      100                     (above TOU)
    i 990..999    20 20 20 80 20 20 20 80 20 20
    i 1000..1003  44 20 80 20

Trailing 4-day means: i 990: 80, 991: 60, 992: 40, 993..999: 35, 1000: 41, 1001: 26,
1002: 41, 1003: 41. So the last day whose trailing mean is >= TOU is i 991: data cost = 992
days (the raw cost is >= TOU as late as i 1002). At day 1000 (i 999): trailing 35 ->
250 x 35 + 10,000 = $18,750/yr (the raw cost, 20, would give 15,000). Converged: the mean of
the last 4 days, (44 + 20 + 80 + 20) / 4 = 41 -> $20,250/yr (the last raw day, 20, would give
15,000); regret 20,250 - 15,000 = $5,250/yr. Cumulative regret: 990 x 80 + 2 x 60 + 24 + 60 =
$79,404. CO2 is 2 kg/day except the last 4 days (1, 2, 3, 6): mean 3 -> 750 kg/yr.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from rllib_office.orchestration.report.tables import Trial, group_figures, mean_curve
from rllib_office.sim.scenario import load_scenario

SCENARIO = load_scenario("officelearn-2021")
COST = np.r_[np.full(990, 100.0), [20, 20, 20, 80, 20, 20, 20, 80, 20, 20], [44, 20, 80, 20]]
CO2 = np.r_[np.full(1000, 2.0), [1, 2, 3, 6]]
SUMMARY = {
    "window_days": 4,
    "tou_usd_per_day": 50.0,
    "oracle_usd_per_day": 20.0,
    "oracle_usd_per_year": 15_000.0,
    "simulated_days": 123,
    "wall_time_s": 9.0,
    "planning_days": 0,
}


def _trial(cost: np.ndarray, group: str = "g") -> Trial:
    days = pd.DataFrame(
        {"day": np.arange(len(cost)), "cost_usd": cost, "co2_kg": CO2, "energy_kwh": np.full(len(cost), 400.0)}
    )
    evals = pd.DataFrame({"day": [0, 500, 1000, 1000, 1004], "cost_usd": [90.0, 60.0, 99.0, 30.0, 25.0]})
    return Trial(group=group, kind="online_sac", summary=SUMMARY, days=days, evals=evals)


def test_one_trials_figures_are_the_hand_derived_ones():
    assert SCENARIO.business_days_per_year == 250 and SCENARIO.social_game_usd_per_year == 10_000
    f = group_figures([_trial(COST)], SCENARIO)["g"]
    assert f["data_cost_days"].mean == 992
    assert f["usd_per_year_at_1000"].mean == pytest.approx(18_750)
    assert f["usd_per_year_at_4000"].mean is None
    assert f["converged_usd_per_year"].mean == pytest.approx(20_250)
    assert f["regret_usd_per_year"].mean == pytest.approx(5_250)
    assert f["cumulative_regret_usd"].mean == pytest.approx(79_404)
    assert f["co2_kg_per_year"].mean == pytest.approx(750)
    assert f["real_days"].mean == 1004 and f["simulated_days"].mean == 123 and f["wall_time_s"].mean == 9


def test_two_seeds_mean_and_standard_error_by_hand():
    """Seed two costs $10 more each day: converged 51 -> $22,750/yr. Mean of 20,250 and 22,750
    is 21,500; for two values the standard error is half their difference, 1,250. Its trailing
    mean is back at 51 >= 50 on the last day: it never stays below TOU (data cost missing)."""
    f = group_figures([_trial(COST), _trial(COST + 10)], SCENARIO)["g"]
    c = f["converged_usd_per_year"]
    assert (c.mean, c.sem, c.n) == (pytest.approx(21_500), pytest.approx(1_250), 2)
    d = f["data_cost_days"]
    assert (d.mean, d.n, d.missing) == (992, 1, 1)
    assert d.text(",.0f", "never") == "992 (1 of 2: never)"
    assert c.text() == "21,500 ± 1,250"


def test_curves_are_the_trailing_mean_and_the_last_evaluation_of_a_day():
    curve = mean_curve([_trial(COST), _trial(COST + 10)])
    assert curve.loc[1000, "mean"] == pytest.approx((35 + 45) / 2)  # the trailing means at day 1000
    assert curve.loc[1002, "mean"] == pytest.approx((26 + 36) / 2)  # raw costs there: 20 and 30
    assert curve.loc[1000, "sem"] == pytest.approx(5.0) and curve.loc[1, "mean"] == pytest.approx(105)
    policy = mean_curve([_trial(COST)], "policy")
    assert policy["mean"].to_dict() == {0: 90.0, 500: 60.0, 1000: 30.0, 1004: 25.0}  # day 1000: its last
