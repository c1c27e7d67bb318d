"""Heterogeneous workers: the office's demand and bill are the mean over its distinct workers."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from rllib_office.sim.office import Office
from rllib_office.sim.responses import make_workers, response_fn
from rllib_office.sim.scenario import load_scenario

PEOPLE = 6


@pytest.mark.parametrize("response", ["curtail_shift_2021", "linear"])
def test_office_demand_is_the_mean_of_each_workers_own_response(response):
    scenario = load_scenario("officelearn-2021", heterogeneity_sd=0.3, people=PEOPLE, response=response)
    office = Office(scenario)
    workers = office.workers
    assert workers.baseline.shape == (PEOPLE, 10) and len(np.unique(workers.baseline[:, 5])) == PEOPLE  # distinct
    points = np.random.default_rng(0).uniform(0, 10, (3, 10))
    respond = response_fn(scenario)
    # Each worker alone (its own baseline, floor and ceiling), then the plain mean over the six.
    alone = []
    for u in range(PEOPLE):
        one = replace(
            workers,
            baseline=workers.baseline[u : u + 1],
            floor=workers.floor[u : u + 1],
            ceiling=workers.ceiling[u : u + 1],
            weight=np.ones(1),
        )
        alone.append(respond(points, one)[:, 0, :])
    mean = sum(alone) / PEOPLE
    np.testing.assert_allclose(office.mean_demand(points), mean, rtol=1e-12)
    assert not np.allclose(office.mean_demand(points), alone[0])  # worker 0 does not stand in for all
    # The bill: billed_people / 1000 kWh per mean worker's Wh, priced hour by hour.
    bills = [scenario.billed_people / 1000 * d @ scenario.tariff for d in alone]
    np.testing.assert_allclose(office.evaluate(points).cost_usd, np.mean(bills, axis=0), rtol=1e-12)


def test_heterogeneity_changes_the_office_and_its_draw_is_the_scenarios():
    base = load_scenario("officelearn-2021", people=PEOPLE)
    hetero = load_scenario("officelearn-2021", people=PEOPLE, heterogeneity_sd=0.3)
    assert make_workers(base).baseline.shape == (1, 10)  # identical workers collapse to one row
    w = make_workers(hetero)
    assert w.weight.sum() == pytest.approx(1.0) and np.all(w.weight == w.weight[0])
    # Lognormal scales of mean one: the workers differ, their mean baseline stays near the base.
    scales = w.baseline[:, 5] / base.baseline[5]
    assert scales.std() > 0.1
    np.testing.assert_allclose(w.baseline, scales[:, None] * base.baseline[None, :], rtol=1e-12)
    points = np.random.default_rng(1).uniform(0, 10, (2, 10))
    assert not np.allclose(Office(hetero).evaluate(points).cost_usd, Office(base).evaluate(points).cost_usd)
    np.testing.assert_array_equal(make_workers(hetero).baseline, w.baseline)  # people_seed fixes the draw
    other = load_scenario("officelearn-2021", people=PEOPLE, heterogeneity_sd=0.3, people_seed=1)
    assert not np.allclose(make_workers(other).baseline, w.baseline)
