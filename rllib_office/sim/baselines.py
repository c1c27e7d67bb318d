"""The non-learning controllers: TOU, Flat and the Oracle (the floor no controller beats).

The oracle has full access to the simulator. For the rank-only curtail_shift models it is
exhaustive over all 10! = 3,628,800 strict orderings of the points (plus TOU's and the flat
signal, which carry ties), vectorized in chunks. For magnitude-sensitive models it runs a
bounded Powell search from TOU, flat and random starts, and reports the best value found with
half the restarts beside the best with all, so a reader sees whether more search helps.
"""

from __future__ import annotations

import itertools
import math
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import minimize

from rllib_office.sim.kpi import annual_co2_kg, annual_cost_usd
from rllib_office.sim.office import DayOutcome, Office
from rllib_office.sim.responses import ORDER_ONLY
from rllib_office.sim.scenario import HOURS, Scenario


def tou_action(scenario: Scenario) -> np.ndarray:
    """TOU passes the grid price on as the signal: action a = g (clipped to the action range)."""
    return np.clip(scenario.tariff, -1.0, 1.0)


def tou_points(scenario: Scenario) -> np.ndarray:
    """TOU's points p = points_max/2 (a + 1) with a = g."""
    return scenario.points_max / 2.0 * (tou_action(scenario) + 1.0)


@dataclass(frozen=True)
class BaselineResult:
    """One controller's day and year, in the units the tables use."""

    usd_per_day: float
    usd_per_year: float
    kwh_per_day: float
    co2_kg_per_year: float
    points: list[float] | None = None
    search: dict[str, Any] = field(default_factory=dict)

    def as_dict(self) -> dict[str, Any]:
        d = asdict(self)
        if self.points is None:
            d.pop("points")
        if not self.search:
            d.pop("search")
        return d


def _result(scenario: Scenario, day: DayOutcome, social_game: bool, **extra: Any) -> BaselineResult:
    usd = float(day.cost_usd[0])
    return BaselineResult(
        usd_per_day=usd,
        usd_per_year=float(annual_cost_usd(usd, scenario, social_game)),
        kwh_per_day=float(day.energy_kwh[0]),
        co2_kg_per_year=float(annual_co2_kg(day.co2_kg[0], scenario)),
        **extra,
    )


def tou(office: Office) -> BaselineResult:
    p = tou_points(office.scenario)
    return _result(office.scenario, office.evaluate(p), True, points=p.tolist())


def flat(office: Office) -> BaselineResult:
    return _result(office.scenario, office.baseline_day(), False)


@dataclass(frozen=True)
class OracleSettings:
    """How hard the oracle searches (exhaustive models ignore the continuous settings)."""

    chunk: int = 400_000
    restarts: int = 16
    seed: int = 0
    maxfev: int = 4000


def _exhaustive(office: Office, settings: OracleSettings) -> tuple[np.ndarray, float, dict[str, Any]]:
    """Every strict ordering of the points, as ranks spread evenly over [0, points_max]."""
    levels = np.linspace(0.0, office.scenario.points_max, HOURS)
    perms = itertools.permutations(range(HOURS))
    dtype = np.dtype((np.int8, HOURS))
    best_cost, best_p, n = math.inf, None, 0
    while True:
        ranks = np.fromiter(itertools.islice(perms, settings.chunk), dtype=dtype)
        if len(ranks) == 0:
            break
        p = levels[ranks]
        cost = office.cost_per_day(p)
        i = int(np.argmin(cost))
        n += len(ranks)
        if cost[i] < best_cost - 1e-12:
            best_cost, best_p = float(cost[i]), p[i]
    info = {"method": f"exhaustive over all {math.factorial(HOURS):,} orderings", "evaluations": n}
    return best_p, best_cost, info


def _continuous(office: Office, settings: OracleSettings) -> tuple[np.ndarray, float, dict[str, Any]]:
    """Bounded Powell from TOU, the flat signal and random starts; points in [0, points_max]."""
    pmax = office.scenario.points_max
    rng = np.random.default_rng(settings.seed)
    starts = [tou_points(office.scenario), np.full(HOURS, pmax / 2)]
    starts += list(rng.uniform(0, pmax, size=(max(settings.restarts - 2, 0), HOURS)))
    evals, bests = 0, []
    best_cost, best_p = math.inf, None
    for x0 in starts:
        res = minimize(
            lambda x: float(office.cost_per_day(x[None, :])[0]),
            x0,
            method="Powell",
            bounds=[(0.0, pmax)] * HOURS,
            options={"maxfev": settings.maxfev, "xtol": 1e-6, "ftol": 1e-10},
        )
        evals += int(res.nfev)
        if res.fun < best_cost:
            best_cost, best_p = float(res.fun), np.clip(res.x, 0.0, pmax)
        bests.append(best_cost)
    half = bests[max(len(bests) // 2 - 1, 0)]
    info = {
        "method": f"bounded Powell, {len(starts)} starts (TOU, flat, {len(starts) - 2} random; seed {settings.seed})",
        "evaluations": evals,
        "best_with_half_the_starts_usd_per_day": half,
        "improvement_from_second_half_usd_per_day": half - best_cost,
    }
    return best_p, best_cost, info


def oracle(office: Office, settings: OracleSettings | None = None) -> BaselineResult:
    """The best points found with full simulator access; never worse than TOU or the flat signal."""
    settings = settings or OracleSettings()
    search = _exhaustive if office.scenario.response in ORDER_ONLY else _continuous
    p, cost, info = search(office, settings)
    for name, cand in (("tou", tou_points(office.scenario)), ("flat signal", np.full(HOURS, 0.0))):
        c = float(office.cost_per_day(cand[None, :])[0])
        info["evaluations"] += 1
        if c < cost - 1e-12:
            p, cost, info["best_from"] = cand, c, name
    info["settings"] = asdict(settings)
    return _result(office.scenario, office.evaluate(p), True, points=p.tolist(), search=info)


def all_baselines(scenario: Scenario, settings: OracleSettings | None = None) -> dict[str, BaselineResult]:
    office = Office(scenario)
    return {"tou": tou(office), "flat": flat(office), "oracle": oracle(office, settings)}
