"""The controller's reward is the spec's formula; the penalty applies exactly below d_hat."""

from __future__ import annotations

import numpy as np
import pytest

from rllib_office.sim.office import Office
from rllib_office.sim.scenario import load_scenario


@pytest.mark.parametrize("reward", ["log_cost_regularized", "log_cost", "neg_cost"])
def test_reward_formula(reward):
    # Strong linear response so that many random days fall below d_hat.
    s = load_scenario("paper", response="linear", multiplier=12.0, reward=reward)
    out = Office(s).evaluate(np.random.default_rng(0).uniform(0, 10, (500, 10)))
    total = out.demand_wh.sum(axis=1)
    below = total < 796.6
    assert below.any() and (~below).any()
    np.testing.assert_array_equal(out.penalty, below)
    g = s.tariff
    expected = {
        "log_cost_regularized": -np.log(out.demand_wh @ g) - 10.0 * below,
        "log_cost": -np.log(out.demand_wh @ g),
        "neg_cost": -out.cost_usd,
    }[reward]
    np.testing.assert_allclose(out.reward, expected)


def test_penalty_threshold_is_strict():
    s = load_scenario("paper", response="linear", multiplier=0.0)
    day = Office(s).evaluate(np.zeros((1, 10)))
    at = load_scenario("paper", response="linear", multiplier=0.0, d_hat_wh=float(day.demand_wh.sum()))
    assert not Office(at).evaluate(np.zeros((1, 10))).penalty[0]  # equal is not below
