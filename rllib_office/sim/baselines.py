"""The non-learning controllers: TOU, Flat and the Oracle (the floor no controller beats).

TOU passes the utility's price on as the signal; Flat deploys no points at all; the oracle is
the best points vector a search with full simulator access finds (rllib_office.sim.oracle),
checked against TOU's points and the flat signal (which carry ties, so no strict ordering is
either).

The harder offices (docs/simulator.md, "Harder offices"):
- noisy: every figure is the expected cost (`Office.evaluate` without a generator, exact), so
  the oracle is the exhaustive one on the expected cost; each also carries its realized mean
  over `realized_days` seeded days (with its standard error);
- mixed (`response: mixed`): the oracle is CMA-ES with restarts of growing population;
- a tariff catalogue: TOU, Flat and the oracle per profile (one exhaustive pass over the
  orderings serves every profile's tariff), reported as the mean over the catalogue, and the
  best single fixed points vector (its expected cost over the catalogue is its cost under the
  catalogue's mean tariff, the cost being linear in the tariff; so it is that tariff's oracle).
The harder offices' baselines are computed once and kept on disk (rllib_office.sim.baseline_cache).
"""

from __future__ import annotations

import copy
import math
from dataclasses import asdict, dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from rllib_office.sim.baseline_cache import cached, content_hash
from rllib_office.sim.kpi import annual_co2_kg, annual_cost_usd
from rllib_office.sim.office import DayOutcome, Office
from rllib_office.sim.responses import ORDER_ONLY
from rllib_office.sim.scenario import HOURS, Scenario, load_scenario

if TYPE_CHECKING:  # the oracle (scipy.optimize, half a second to import) loads where a baseline is computed
    from rllib_office.sim.oracle import Found, OracleSettings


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


def oracle(
    office: Office,
    settings: OracleSettings | None = None,
    found: Found | None = None,
) -> BaselineResult:
    """The best points found with full simulator access (rllib_office.sim.oracle's search for
    the office); never worse than TOU or the flat signal.

    `found`: a search already run (the catalogue's shared exhaustive pass), checked the same way."""
    from rllib_office.sim.oracle import OracleSettings, search_for

    settings = settings or OracleSettings()
    if found is None:
        found = search_for(office.scenario)(office, settings, tou_points(office.scenario))
    p, cost, info = found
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
    from rllib_office.sim.oracle import exhaustive_many, search_for

    cat = scenario.tariff_catalogue
    tariffs = np.vstack([cat, cat.mean(axis=0)])  # the last: the catalogue's mean tariff
    fixed = [load_scenario(scenario, tariffs=None, tariff_usd_per_kwh=g.tolist()) for g in tariffs]
    offices = [Office(s) for s in fixed]
    if scenario.response in ORDER_ONLY:
        found = exhaustive_many(offices[0], tariffs, settings)
    else:
        found = [search_for(s)(o, settings, tou_points(s)) for s, o in zip(fixed, offices, strict=True)]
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


_IN_PROCESS: dict[str, dict[str, dict[str, Any]]] = {}  # content hash -> figures: the paper's offices, per process


def all_baselines(scenario: Scenario, settings: OracleSettings | None = None) -> dict[str, BaselineResult]:
    """TOU, Flat and the oracle (and, with a tariff catalogue, the best fixed points vector).
    The paper's offices take seconds (an exhaustive search over 10! orderings), so they are
    never cached on disk, but kept for the process by content: a report calls this per office
    and per trial, and a test process for every kept sweep."""
    from rllib_office.sim.oracle import OracleSettings

    settings = settings or OracleSettings()
    if scenario.noise is None and scenario.mix is None and scenario.tariffs is None:
        key = content_hash(scenario, settings)
        if key not in _IN_PROCESS:
            _IN_PROCESS[key] = {k: asdict(v) for k, v in _compute_baselines(scenario, settings).items()}
        return {k: BaselineResult(**copy.deepcopy(v)) for k, v in _IN_PROCESS[key].items()}

    def compute() -> dict[str, dict[str, Any]]:
        return {k: asdict(v) for k, v in _compute_baselines(scenario, settings).items()}

    return {k: BaselineResult(**v) for k, v in cached(scenario, settings, compute).items()}
