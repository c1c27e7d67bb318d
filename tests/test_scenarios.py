"""The spec's figures (docs/simulator.md) to the cent, and the baselines' ordering."""

from __future__ import annotations

import numpy as np
import pytest

from rllib_office.sim.baselines import all_baselines, tou_points
from rllib_office.sim.office import Office
from rllib_office.sim.scenario import load_scenario


@pytest.fixture(scope="module")
def results():
    return {name: all_baselines(load_scenario(name)) for name in ("paper", "officelearn-2021")}


@pytest.mark.parametrize(
    "scenario, flat, tou",
    [("paper", 125.27, 78.04), ("officelearn-2021", 134.24, 75.88)],
)
def test_flat_and_tou_per_day_to_the_cent(results, scenario, flat, tou):
    assert round(results[scenario]["flat"].usd_per_day, 2) == flat
    assert round(results[scenario]["tou"].usd_per_day, 2) == tou


def test_paper_annual_figures(results):
    r = results["paper"]
    assert round(r["flat"].usd_per_year) == 31_318  # no Social Game for Flat
    assert round(r["tou"].usd_per_year) == 29_511  # with the game's $10,000
    assert r["tou"].usd_per_day == pytest.approx(78.04218, abs=1e-9)


def test_officelearn_2021_annual_figures(results):
    r = results["officelearn-2021"]
    assert round(r["tou"].usd_per_year) == 28_970
    assert round(r["flat"].usd_per_year) == 33_561
    assert round(r["oracle"].usd_per_year) == 20_493


def test_oracle_never_above_tou(results):
    for r in results.values():
        assert r["oracle"].usd_per_day <= r["tou"].usd_per_day + 1e-12


def test_nothing_beats_tou_on_the_paper_office(results):
    r = results["paper"]
    assert r["oracle"].usd_per_day == pytest.approx(r["tou"].usd_per_day, abs=1e-9)
    assert r["oracle"].search["evaluations"] >= 3_628_800  # every ordering was tried


def test_officelearn_2021_oracle(results):
    oracle = results["officelearn-2021"]["oracle"]
    assert oracle.usd_per_day <= 41.98
    assert oracle.usd_per_day == pytest.approx(41.97275, abs=1e-5)
    # The spec's example ordering reaches the same optimum.
    office = Office(load_scenario("officelearn-2021"))
    ranks = np.array([5, 6, 7, 8, 0, 2, 3, 4, 1, 9], dtype=float)
    assert office.cost_per_day(ranks[None])[0] == pytest.approx(oracle.usd_per_day, abs=1e-9)


def test_oracle_reports_its_search(results):
    oracle = results["officelearn-2021"]["oracle"].as_dict()
    assert set(oracle) >= {"usd_per_day", "usd_per_year", "kwh_per_day", "co2_kg_per_year", "points", "search"}
    assert len(oracle["points"]) == 10
    assert {"method", "evaluations", "settings"} <= set(oracle["search"])


def test_continuous_oracle_beats_tou_and_more_search_does_not_help():
    r = all_baselines(load_scenario("paper", response="sinusoidal", multiplier=20.0))
    assert r["oracle"].usd_per_day <= r["tou"].usd_per_day
    assert r["oracle"].search["improvement_from_second_half_usd_per_day"] == pytest.approx(0.0, abs=0.01)


def test_tou_is_the_tariff_passed_on():
    s = load_scenario("paper")
    np.testing.assert_allclose(tou_points(s), 5 * (s.tariff + 1))


def test_carbon_is_pge_factor():
    r = all_baselines(load_scenario("paper"))["flat"]
    kwh = 500 * 1262.74 / 1000
    assert r.kwh_per_day == pytest.approx(kwh)
    assert r.co2_kg_per_year == pytest.approx(250 * kwh * 0.52 * 0.45359237)
