"""A run's scores from its tables: money against TOU and the oracle, carbon, data cost.

Pure functions of `days.parquet` and `evals.parquet` (docs/method.md, "The scores"):
- deployed cost: what the building pays each real day, exploration included;
- data cost: the number of real days before the trailing mean (window W, stated in the result)
  of the deployed daily cost falls below TOU's (by more than half a cent: `TIE_USD_PER_DAY`) and
  stays below to the end of the run;
- the dip (a fine-tuning's): the largest trailing window's mean of the deployed cost above the
  pretrained policy's first evaluation, of the windows ending within the first `score.dip_days`;
- annual cost = business days x $/day + the Social Game's yearly cost (every RL controller
  runs the game); regret = what was paid above the oracle.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any, NamedTuple

import numpy as np
import pandas as pd

from rllib_office.orchestration.config.experiment import Experiment
from rllib_office.sim.baselines import all_baselines
from rllib_office.sim.kpi import annual_co2_kg, annual_cost_usd
from rllib_office.sim.scenario import Scenario


def trailing_mean(cost: np.ndarray, window: int) -> np.ndarray:
    """The trailing mean of a daily series over `window` days (fewer at the start): the one
    smoothing every score, table and curve of the suite uses."""
    return pd.Series(np.asarray(cost, float)).rolling(window, min_periods=1).mean().to_numpy()


# What "below TOU" means in the data cost: below by more than half a cent a day. A trailing mean
# of days that deployed TOU's points equals TOU's cost, but its float sum lands a few ulps either
# side depending on the summation (pandas' rolling sum, a cumulative-sum difference, fsum): on a
# kept run that deploys TOU's points on 98% of days 165-619, those give data costs of 619, 165
# and 619 with an exact comparison, and all 632 with this tie.
TIE_USD_PER_DAY = 0.005


def data_cost_days(cost: np.ndarray, tou_usd_per_day: float, window: int) -> int | None:
    """Real days until the trailing mean cost falls below TOU (by more than `TIE_USD_PER_DAY`:
    within it, a day is TOU's) and stays there; None if never."""
    if len(cost) == 0:
        return None
    trailing = trailing_mean(cost, window)
    above = np.flatnonzero(trailing >= tou_usd_per_day - TIE_USD_PER_DAY)
    if len(above) == 0:
        return 0
    last = int(above[-1])
    return None if last == len(cost) - 1 else last + 1


class Dip(NamedTuple):
    """A fine-tuning's dip (`dip`): $/day above its first evaluation (0: never above), the day
    (0-based) its worst trailing window ends, and that window's mean $/day."""

    usd_per_day: float
    peak_day: int
    worst_usd_per_day: float


def dip(cost: np.ndarray, first_eval_usd_per_day: float, window: int, within_days: int) -> Dip:
    """How far a fine-tuning's deployed cost rose above where it started: the largest mean of
    `window` whole days (a trailing window ending within the first `within_days` real days; a
    window of the first few days alone is one noisy day or a few, not a window's cost) against
    the first evaluation's cost (the pretrained policy, before any update)."""
    trailing = trailing_mean(cost, window)[window - 1 : within_days]
    if len(trailing) == 0:
        raise ValueError(f"dip: no whole {window}-day window ends within the first {within_days} of {len(cost)} days")
    peak = int(np.argmax(trailing))
    worst = float(trailing[peak])
    return Dip(max(0.0, worst - first_eval_usd_per_day), peak + window - 1, worst)


def _annual(scenario: Scenario, usd_per_day: float | None) -> float | None:
    return None if usd_per_day is None else float(annual_cost_usd(usd_per_day, scenario, True))


def data_days_account(exp: Experiment, scenario: Scenario, tou_usd_per_day: float) -> dict[str, float]:
    """What DAgger's random planning-model data days cost: as billed (TOU, the paper's assumption)
    and at what their random points really cost on the target office (the same seeded days the
    model was fit on), in $ over those days and as $/yr."""
    from rllib_office.planning.fit import data_days
    from rllib_office.sim.office import Office

    office = Office(scenario)
    points, demand = data_days(exp.planning_model_config(), office)
    real = office.outcome(points, demand).cost_usd
    n = len(real)
    return {
        "data_days": n,
        "data_days_billed_usd": tou_usd_per_day * n,
        "data_days_billed_usd_per_year": _annual(scenario, tou_usd_per_day),
        "data_days_real_usd": float(real.sum()),
        "data_days_real_usd_per_year": _annual(scenario, float(real.mean())),
    }


def run_summary(exp: Experiment, run_dir: Path, counts: dict[str, int], wall_time_s: float) -> dict[str, Any]:
    """The summary.json of a finished run: the scores every controller has (a kind's own come
    from its registry entry, rllib_office.orchestration.training.controllers)."""
    scenario = exp.office
    base = all_baselines(scenario)
    tou, oracle = base["tou"].usd_per_day, base["oracle"].usd_per_day
    w = exp.score.window_days
    days = pd.read_parquet(run_dir / "days.parquet")
    evals = pd.read_parquet(run_dir / "evals.parquet")
    cost = days["cost_usd"].to_numpy(float)
    out: dict[str, Any] = {
        "name": exp.name,
        "kind": exp.kind,
        "scenario": scenario.name,
        "source": scenario.source,
        "seed": exp.seed,
        "real_days": int(counts["real_days"]),
        "simulated_days": int(counts["simulated_days"]),
        "planning_days": int(counts.get("planning_days", 0)),  # DAgger's planning-model days (simulated)
        "window_days": w,
        "tou_usd_per_day": tou,
        "oracle_usd_per_day": oracle,
        "tou_usd_per_year": base["tou"].usd_per_year,
        "oracle_usd_per_year": base["oracle"].usd_per_year,
        "wall_time_s": wall_time_s,
    }
    # The harder offices: a noisy office's figures above are expected costs, its realized ones
    # here; a tariff catalogue's are means over its profiles, with the best fixed points vector.
    for name, r in base.items():
        if r.realized_usd_per_day is not None:
            out[f"{name}_realized_usd_per_day"] = r.realized_usd_per_day
    if "best_fixed" in base:
        out["best_fixed_usd_per_day"] = base["best_fixed"].usd_per_day
    if len(cost):
        trailing = trailing_mean(cost, w)
        final = float(cost[-w:].mean())
        out.update(
            {
                "data_cost_days": data_cost_days(cost, tou, w),
                "final_usd_per_day": final,
                "final_usd_per_year": _annual(scenario, final),
                "best_usd_per_year": _annual(scenario, float(trailing.min())),
                "regret_usd": float((cost - oracle).sum()),
                "final_regret_usd_per_year": _annual(scenario, final) - base["oracle"].usd_per_year,
                "final_co2_kg_per_year": float(annual_co2_kg(days["co2_kg"].to_numpy()[-w:].mean(), scenario)),
            }
        )
    if len(evals):
        e = evals["cost_usd"].to_numpy(float)
        out.update(
            {
                "eval_final_usd_per_year": _annual(scenario, float(e[-1])),
                "eval_best_usd_per_year": _annual(scenario, float(e.min())),
                "eval_first_usd_per_year": _annual(scenario, float(e[0])),
            }
        )
    dip_days = exp.score.dip_days
    if exp.init_from is not None and dip_days is not None and len(cost) >= w and dip_days >= w and len(evals):
        d = dip(cost, float(evals["cost_usd"].iloc[0]), w, dip_days)
        out.update({"dip_days": dip_days, "dip_usd_per_day": d.usd_per_day, "dip_peak_day": d.peak_day})
    return out
