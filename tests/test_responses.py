"""Response models: hand-checked cases and properties on random points (hypothesis)."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from rllib_office.sim.office import Office
from rllib_office.sim.responses import DETERMINISTIC, make_workers, response_fn
from rllib_office.sim.scenario import load_scenario

B = np.array([15.09, 35.6, 123.5, 148.7, 158.49, 149.13, 159.32, 157.62, 158.8, 156.49])
points = arrays(np.float64, (10,), elements=st.floats(0.0, 10.0, allow_nan=False))


def demand(response: str, p: np.ndarray, **overrides) -> np.ndarray:
    s = load_scenario("paper", response=response, **overrides)
    return response_fn(s)(np.atleast_2d(p), make_workers(s))[:, 0, :]


def test_floor_and_ceiling_of_the_baseline():
    w = make_workers(load_scenario("paper"))
    assert w.floor[0] == pytest.approx(22.3015)
    assert w.ceiling[0] == pytest.approx(152.1085)


@settings(deadline=None)  # no wall-clock deadline: the first example may pay numba's compile
@given(level=st.floats(0.0, 10.0))
def test_flat_signal_leaves_paper_curtail_shift_workers_at_baseline(level):
    np.testing.assert_allclose(demand("curtail_shift", np.full(10, level))[0], B)


@settings(max_examples=60, deadline=None)
@given(p=points, m=st.floats(0.0, 30.0), response=st.sampled_from(sorted(DETERMINISTIC)))
def test_deterministic_demand_stays_within_floor_and_ceiling(p, m, response):
    kw = {} if response == "threshold_exp" else {"multiplier": m}
    d = demand(response, p, **kw)
    assert np.all(d >= 22.3015 - 1e-9) and np.all(d <= 152.1085 + 1e-9)


@settings(max_examples=80, deadline=None)
@given(p=points)
def test_paper_curtail_shift_keeps_fixed_and_shiftable_energy(p):
    d = demand("curtail_shift", p)[0]
    # Energy lost is exactly the curtailable part of at most 3 hours, all above the minimum.
    lost = (B.sum() - d.sum()) / 0.3
    curtailed = [h for h in range(10) if p[h] > p.min()]
    candidates = {round(sum(B[list(c)]), 6) for c in _subsets(curtailed, max_size=3)}
    assert round(lost, 6) in candidates
    assert d.sum() >= 0.7 * B.sum() - 1e-9
    assert np.all(d >= 0.4 * B - 1e-9)  # the fixed part never moves


@settings(max_examples=80, deadline=None)
@given(p=points)
def test_2021_curtail_shift_conserves_fixed_and_shiftable_energy(p):
    d = demand("curtail_shift_2021", p)[0]
    lowest = np.argsort(p, kind="stable")[:5]
    keep = np.ones(10)
    keep[lowest] = 0
    assert d.sum() == pytest.approx((-0.1 + 0.7) * B.sum() + 0.4 * (B * keep).sum())


def _subsets(items, max_size):
    from itertools import combinations

    for k in range(min(max_size, len(items)) + 1):
        yield from combinations(items, k)


@settings(max_examples=60, deadline=None)
@given(p=points, response=st.sampled_from(["curtail_shift", "curtail_shift_2021"]))
def test_only_the_order_of_points_matters_to_curtail_shift(p, response):
    # The dense ranks keep the order and the ties of the points and nothing else.
    ranks = np.unique(p, return_inverse=True)[1].astype(float)
    np.testing.assert_allclose(demand(response, p), demand(response, ranks))
    np.testing.assert_allclose(demand(response, p), demand(response, 0.5 + 0.9 * ranks**2))


def test_paper_shift_goes_to_the_nearest_then_earlier_minimum():
    p = np.array([5, 5, 1, 5, 9, 5, 1, 5, 5, 5], dtype=float)
    d = demand("curtail_shift", p)[0]
    # Curtail: hours strictly above the minimum with the highest points: 4, then 0 and 1 (ties
    # go to the earlier hour). Shift: 4's part ties between hours 2 and 6 at distance 2 -> 2.
    keep = np.ones(10)
    keep[[4, 0, 1]] = 0
    expected = 0.4 * B + 0.3 * B * keep
    moves = {0: 2, 1: 2, 3: 2, 4: 2, 5: 6, 7: 6, 8: 6, 9: 6}
    for t in range(10):
        expected[moves.get(t, t)] += 0.3 * B[t]
    np.testing.assert_allclose(d, expected)


def test_2021_shift_goes_to_the_first_minimum_even_on_a_tie():
    p = np.full(10, 3.0)
    d = demand("curtail_shift_2021", p)[0]
    # Flat points: the 5 first hours are "lowest" (stable), every window's first minimum is lo.
    keep = np.array([0, 0, 0, 0, 0, 1, 1, 1, 1, 1.0])
    expected = B * (-0.1 + 0.4 * keep)
    for t in range(10):
        expected[max(t - 3, 0)] += 0.7 * B[t]
    np.testing.assert_allclose(d, expected)


def test_2021_deterministic_rescales_to_floor_and_ceiling():
    rng = np.random.default_rng(1)
    for response in ("linear_2021", "sinusoidal_2021", "threshold_exp_2021"):
        d = demand(response, rng.uniform(0, 10, 10), multiplier=10.0)[0]
        assert d.min() == pytest.approx(22.3015) and d.max() == pytest.approx(152.1085)


def test_paper_linear_formula():
    p = np.linspace(0, 10, 10)
    np.testing.assert_allclose(demand("linear", p, multiplier=7.0)[0], np.clip(B - 7 * p, 22.3015, 152.1085))


def test_heterogeneous_workers_are_vectorized_and_deterministic():
    s = load_scenario("paper", heterogeneity_sd=0.2, people=500)
    a, b = Office(s), Office(s)
    assert a.workers.baseline.shape == (500, 10)
    p = np.random.default_rng(0).uniform(0, 10, (4, 10))
    np.testing.assert_array_equal(a.evaluate(p).cost_usd, b.evaluate(p).cost_usd)
