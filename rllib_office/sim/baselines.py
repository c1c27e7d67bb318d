"""The non-learning controllers: TOU, Flat and the Oracle (the floor no controller beats).

The oracle has full access to the simulator. For the rank-only curtail_shift models it is
exhaustive over all 10! = 3,628,800 strict orderings of the points (plus TOU's and the flat
signal, which carry ties), vectorized in chunks. For magnitude-sensitive models it runs a
bounded Powell search from TOU, flat and random starts, and reports the best value found with
half the restarts beside the best with all, so a reader sees whether more search helps.

The harder offices (docs/simulator.md, "Harder offices"):
- noisy: every figure is the expected cost (`Office.evaluate` without a generator, exact), so
  the oracle is the exhaustive one on the expected cost; each also carries its realized mean
  over `realized_days` seeded days (with its standard error);
- mixed (`response: mixed`): the oracle is CMA-ES with restarts of growing population (IPOP,
  the `cmaes` package) from TOU, the flat signal and random means;
- a tariff catalogue: TOU, Flat and the oracle per profile (one exhaustive pass over the
  orderings serves every profile's tariff), reported as the mean over the catalogue, and the
  best single fixed points vector (its expected cost over the catalogue is its cost under the
  catalogue's mean tariff, the cost being linear in the tariff; so it is that tariff's oracle).
The harder offices' baselines are cached on disk (`paths.cache_dir()/baselines/HASH.json`),
keyed by the scenario's content, the settings and `CACHE_VERSION`, so each is computed once.
"""

from __future__ import annotations

import hashlib
import itertools
import json
import math
import os
from collections.abc import Iterator
from dataclasses import asdict, dataclass, field
from typing import Any

import numpy as np
from scipy.optimize import minimize

from rllib_office.sim.kpi import annual_co2_kg, annual_cost_usd
from rllib_office.sim.office import DayOutcome, Office
from rllib_office.sim.responses import ORDER_ONLY
from rllib_office.sim.scenario import HOURS, Scenario, load_scenario

CACHE_VERSION = 4  # bump when a kernel or a search changes what a cached figure would be


def tou_action(scenario: Scenario, tariff: np.ndarray | None = None) -> np.ndarray:
    """TOU passes the grid price on as the signal: action a = g (clipped to the action range);
    `tariff`: the day's, in an office with a catalogue."""
    return np.clip(scenario.tariff if tariff is None else tariff, -1.0, 1.0)


def tou_points(scenario: Scenario, tariff: np.ndarray | None = None) -> np.ndarray:
    """TOU's points p = points_max/2 (a + 1) with a = g."""
    return scenario.points_max / 2.0 * (tou_action(scenario, tariff) + 1.0)


@dataclass(frozen=True)
class BaselineResult:
    """One controller's day and year, in the units the tables use."""

    usd_per_day: float
    usd_per_year: float
    kwh_per_day: float
    co2_kg_per_year: float
    points: list[float] | None = None
    search: dict[str, Any] = field(default_factory=dict)
    # A noisy office: the mean $/day of `realized_days` seeded days, and its standard error.
    realized_usd_per_day: float | None = None
    realized_se_usd_per_day: float | None = None

    def as_dict(self) -> dict[str, Any]:
        d = asdict(self)
        for key in ("points", "realized_usd_per_day", "realized_se_usd_per_day"):
            if d[key] is None:
                d.pop(key)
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
    cma_restarts: int = 20  # the mixed office: CMA-ES runs, population doubling each (IPOP)
    cma_max_doublings: int = 4  # the population stops doubling at base x 2^4
    cma_generations: int = 300  # at most, per run
    realized_days: int = 20_000  # a noisy office: seeded days behind each realized figure


def ordering_chunks(points_max: float, chunk: int) -> Iterator[np.ndarray]:
    """Every strict ordering of the 10 points, as ranks spread evenly over [0, points_max],
    in arrays of at most `chunk` days (N, 10): the exhaustive searches' one enumeration."""
    levels = np.linspace(0.0, points_max, HOURS)
    perms = itertools.permutations(range(HOURS))
    while len(ranks := np.fromiter(itertools.islice(perms, chunk), dtype=np.dtype((np.int8, HOURS)))):
        yield levels[ranks]


def _exhaustive(office: Office, settings: OracleSettings) -> tuple[np.ndarray, float, dict[str, Any]]:
    """Every strict ordering of the points, as ranks spread evenly over [0, points_max]."""
    best_cost, best_p, n = math.inf, None, 0
    for p in ordering_chunks(office.scenario.points_max, settings.chunk):
        cost = office.cost_per_day(p)
        i = int(np.argmin(cost))
        n += len(p)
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


def _cma_run(office: Office, mean: np.ndarray, sigma: float, population: int, seed: int, generations: int):
    """One CMA-ES run in [0, points_max]^10, a population per batched `Office.evaluate`:
    (best points, best cost, evaluations)."""
    from cmaes import CMA

    pmax = office.scenario.points_max
    es = CMA(mean=mean, sigma=sigma, bounds=np.tile([0.0, pmax], (HOURS, 1)), seed=seed, population_size=population)
    best_cost, best_p, evals = math.inf, mean, 0
    for _ in range(generations):
        xs = np.array([es.ask() for _ in range(es.population_size)])
        cost = office.cost_per_day(xs)
        evals += len(xs)
        es.tell(list(zip(xs, cost, strict=True)))
        i = int(np.argmin(cost))
        if cost[i] < best_cost:
            best_cost, best_p = float(cost[i]), xs[i].copy()
        if es.should_stop():
            break
    return best_p, best_cost, evals


def _cma(office: Office, settings: OracleSettings) -> tuple[np.ndarray, float, dict[str, Any]]:
    """CMA-ES with restarts: IPOP (each run doubles the population), each run polished by a
    local run (sigma points_max / 200) from its best.

    Runs start at TOU, the flat signal, the one-hour-singled-out vectors, then random means. The
    best found with half the runs is reported beside the best with all, so a reader sees whether
    more search helps.
    """
    pmax = office.scenario.points_max
    rng = np.random.default_rng(settings.seed)
    # Starts: TOU, the flat signal, each "one hour singled out" vector (every hour at points_max
    # but one at 0: curtail_shift_2021 workers see a strict order there), then random means.
    singled = np.full((HOURS, HOURS), pmax) - pmax * np.eye(HOURS)
    means = [tou_points(office.scenario), np.full(HOURS, pmax / 2), *singled]
    means = means[: settings.cma_restarts]
    means += list(rng.uniform(0, pmax, size=(max(settings.cma_restarts - len(means), 0), HOURS)))
    sigmas = [pmax / 4, pmax / 4, *[pmax / 10] * HOURS, *[pmax / 4] * len(means)]
    base_pop = 4 + int(3 * math.log(HOURS))
    evals, bests = 0, []
    best_cost, best_p = math.inf, None
    for r, mean in enumerate(means):
        seed = settings.seed + 2 * r
        pop = base_pop * 2 ** min(r, settings.cma_max_doublings)
        p1, c1, n1 = _cma_run(office, mean, sigmas[r], pop, seed, settings.cma_generations)
        p2, c2, n2 = _cma_run(office, p1, pmax / 200, base_pop, seed + 1, settings.cma_generations)
        evals += n1 + n2
        for p, c in ((p1, c1), (p2, c2)):
            if c < best_cost:
                best_cost, best_p = c, p
        bests.append(best_cost)
    half = bests[max(len(bests) // 2 - 1, 0)]
    info = {
        "method": (
            f"CMA-ES (cmaes), {len(means)} runs, IPOP population {base_pop} doubling per run (at most "
            f"{settings.cma_max_doublings} times), each polished by a local run; at most "
            f"{settings.cma_generations} generations a run (from TOU, flat, {min(len(means) - 2, HOURS)} "
            f"one-hour-singled-out vectors, {max(len(means) - 2 - HOURS, 0)} random means; seed {settings.seed})"
        ),
        "evaluations": evals,
        "best_so_far_per_run_usd_per_day": bests,
        "best_with_half_the_starts_usd_per_day": half,
        "improvement_from_second_half_usd_per_day": half - best_cost,
    }
    return best_p, best_cost, info


def _search_for(scenario: Scenario):
    if scenario.response == "mixed":
        return _cma
    return _exhaustive if scenario.response in ORDER_ONLY else _continuous


def oracle(
    office: Office,
    settings: OracleSettings | None = None,
    found: tuple[np.ndarray, float, dict[str, Any]] | None = None,
) -> BaselineResult:
    """The best points found with full simulator access; never worse than TOU or the flat signal.

    `found`: a search already run (the catalogue's shared exhaustive pass), checked the same way."""
    settings = settings or OracleSettings()
    p, cost, info = found if found is not None else _search_for(office.scenario)(office, settings)
    info = dict(info)
    for name, cand in (("tou", tou_points(office.scenario)), ("flat signal", np.full(HOURS, 0.0))):
        c = float(office.cost_per_day(cand[None, :])[0])
        info["evaluations"] += 1
        if c < cost - 1e-12:
            p, cost, info["best_from"] = cand, c, name
    info["settings"] = asdict(settings)
    return _result(office.scenario, office.evaluate(p), True, points=p.tolist(), search=info)


def _with_realized(office: Office, r: BaselineResult, settings: OracleSettings) -> BaselineResult:
    """A noisy office's figure with its realized mean over seeded days (Flat: no points at all)."""
    n, rng = settings.realized_days, np.random.default_rng(settings.seed)
    if r.points is None:
        d = np.broadcast_to(office.workers.baseline, (n, *office.workers.baseline.shape))
        day = office.outcome(np.full((n, HOURS), np.nan), office.realized_mean(d, rng))
    else:
        day = office.evaluate(np.tile(r.points, (n, 1)), rng=rng)
    cost = day.cost_usd
    se = float(cost.std(ddof=1) / math.sqrt(n))
    return BaselineResult(**{**asdict(r), "realized_usd_per_day": float(cost.mean()), "realized_se_usd_per_day": se})


def _exhaustive_many(office: Office, tariffs: np.ndarray, settings: OracleSettings) -> list[tuple]:
    """`_exhaustive` for several tariffs (K, 10) in one pass: each chunk's demand is computed
    once and billed under every tariff (by `Office.outcome`)."""
    best = [(math.inf, None)] * len(tariffs)
    n = 0
    for p in ordering_chunks(office.scenario.points_max, settings.chunk):
        dbar = office.mean_demand(p)
        n += len(p)
        for k, g in enumerate(tariffs):
            cost = office.outcome(p, dbar, g).cost_usd
            i = int(np.argmin(cost))
            if cost[i] < best[k][0] - 1e-12:
                best[k] = (float(cost[i]), p[i])
    info = {
        "method": f"exhaustive over all {math.factorial(HOURS):,} orderings (one pass for {len(tariffs)} tariffs)",
        "evaluations": n,
    }
    return [(bp, bc, info) for bc, bp in best]


def _mean_result(scenario: Scenario, rows: list[BaselineResult], social_game: bool, **extra: Any) -> BaselineResult:
    usd = float(np.mean([r.usd_per_day for r in rows]))
    return BaselineResult(
        usd_per_day=usd,
        usd_per_year=float(annual_cost_usd(usd, scenario, social_game)),
        kwh_per_day=float(np.mean([r.kwh_per_day for r in rows])),
        co2_kg_per_year=float(np.mean([r.co2_kg_per_year for r in rows])),
        **extra,
    )


def _catalogue_baselines(scenario: Scenario, settings: OracleSettings) -> dict[str, BaselineResult]:
    """TOU, Flat, the oracle and the best fixed points vector per profile; their catalogue means."""
    cat = scenario.tariff_catalogue
    tariffs = np.vstack([cat, cat.mean(axis=0)])  # the last: the catalogue's mean tariff
    fixed = [load_scenario(scenario, tariffs=None, tariff_usd_per_kwh=g.tolist()) for g in tariffs]
    offices = [Office(s) for s in fixed]
    if scenario.response in ORDER_ONLY:
        found = _exhaustive_many(offices[0], tariffs, settings)
    else:
        found = [_search_for(s)(o, settings) for s, o in zip(fixed, offices, strict=True)]
    best = [oracle(o, settings, f) for o, f in zip(offices, found, strict=True)]
    fixed_points = np.asarray(best[-1].points)
    rows = []
    for k, o in enumerate(offices[:-1]):
        rows.append(
            {
                "tou": tou(o),
                "flat": flat(o),
                "oracle": best[k],
                "best_fixed": _result(o.scenario, o.evaluate(fixed_points), True, points=fixed_points.tolist()),
            }
        )
    per_profile = [
        {
            "profile": k,
            "tariff": cat[k].tolist(),
            **{n: r.usd_per_day for n, r in row.items()},
            "oracle_points": row["oracle"].points,
        }
        for k, row in enumerate(rows)
    ]
    shared = scenario.response in ORDER_ONLY  # one pass served every tariff
    searched = found[0][2]["evaluations"] if shared else sum(f[2]["evaluations"] for f in found)
    search = {
        "method": f"per profile: {best[0].search['method']}; the mean over the {len(cat)} profiles",
        "evaluations": searched + 2 * len(best),  # and TOU and the flat signal per tariff
        "per_profile": per_profile,
    }
    fixed_search = {
        "method": "the oracle of the catalogue's mean tariff (the expected cost over the catalogue)",
        "evaluations": best[-1].search["evaluations"],
    }
    return {
        "tou": _mean_result(scenario, [r["tou"] for r in rows], True),
        "flat": _mean_result(scenario, [r["flat"] for r in rows], False),
        "oracle": _mean_result(scenario, [r["oracle"] for r in rows], True, search=search),
        "best_fixed": _mean_result(
            scenario, [r["best_fixed"] for r in rows], True, points=fixed_points.tolist(), search=fixed_search
        ),
    }


def _compute_baselines(scenario: Scenario, settings: OracleSettings) -> dict[str, BaselineResult]:
    if scenario.tariffs is not None:
        return _catalogue_baselines(scenario, settings)
    office = Office(scenario)
    out = {"tou": tou(office), "flat": flat(office), "oracle": oracle(office, settings)}
    if scenario.noise is not None:
        out = {name: _with_realized(office, r, settings) for name, r in out.items()}
    return out


def content_hash(scenario: Scenario, settings: OracleSettings) -> str:
    """sha256 of the scenario's full content, the oracle's settings and CACHE_VERSION."""
    key = {"scenario": scenario.model_dump(mode="json"), "settings": asdict(settings), "version": CACHE_VERSION}
    return hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()


def _cached(scenario: Scenario, settings: OracleSettings) -> dict[str, BaselineResult]:
    """The harder offices' baselines, read from the cache or computed once and written there."""
    from rllib_office.paths import cache_dir

    path = cache_dir() / "baselines" / f"{content_hash(scenario, settings)}.json"
    if path.exists():
        return {k: BaselineResult(**v) for k, v in json.loads(path.read_text()).items()}
    out = _compute_baselines(scenario, settings)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".tmp{os.getpid()}")
    tmp.write_text(json.dumps({k: asdict(v) for k, v in out.items()}))
    tmp.replace(path)  # atomic: concurrent trials never read half a file
    return out


def all_baselines(scenario: Scenario, settings: OracleSettings | None = None) -> dict[str, BaselineResult]:
    """TOU, Flat and the oracle (and, with a tariff catalogue, the best fixed points vector)."""
    settings = settings or OracleSettings()
    if scenario.noise is None and scenario.mix is None and scenario.tariffs is None:
        return _compute_baselines(scenario, settings)  # the paper's offices: seconds, never cached
    return _cached(scenario, settings)
