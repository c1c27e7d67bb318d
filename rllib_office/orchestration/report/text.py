"""The report's words: what a good run of the sweep shows, and what this one shows.

results.md prints the sweep's `expect:` (its YAML says what a good run looks like, so a reader
can tell a good run from a broken one), then one line per controller: its deployed cost at the
start and at the end against TOU and the oracle, its data cost, and its deterministic policy's
cost, with the gap between the two explained: the deployed actions are sampled around the
policy (SAC explores), so the real office pays for exploration that the policy's cost omits.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rllib_office.orchestration.report.tables import Stat, Trial
from rllib_office.sim.kpi import annual_cost_usd
from rllib_office.sim.scenario import Scenario


def _mean(values: list[float]) -> float:
    return float(np.mean(values))


def group_lines(trials: list[Trial], scenario: Scenario, baselines: dict[str, Any]) -> dict[str, dict[str, float]]:
    """Per group, in $/yr (means over seeds): the deployed cost over the first and the last
    window, the policy's first and last evaluation."""
    per: dict[str, list[Trial]] = {}
    for t in trials:
        per.setdefault(t.group, []).append(t)
    out = {}
    for group, members in per.items():
        w = int(members[0].summary["window_days"])
        first = _mean([t.deployed_cost()[:w].mean() for t in members])
        last = _mean([t.deployed_cost()[-w:].mean() for t in members])
        p0 = _mean([float(t.evals["cost_usd"].iloc[0]) for t in members if len(t.evals)] or [float("nan")])
        p1 = _mean([float(t.evals["cost_usd"].iloc[-1]) for t in members if len(t.evals)] or [float("nan")])
        out[group] = {
            "deployed_first_window_usd_per_year": float(annual_cost_usd(first, scenario)),
            "deployed_last_window_usd_per_year": float(annual_cost_usd(last, scenario)),
            "policy_first_usd_per_year": float(annual_cost_usd(p0, scenario)),
            "policy_last_usd_per_year": float(annual_cost_usd(p1, scenario)),
        }
    return out


def shows_markdown(
    lines: dict[str, dict[str, float]], figures: dict[str, dict[str, Stat]], baselines: dict, window: int, expect: str
) -> str:
    """The `## What a good run shows` and `## What this run shows` sections of results.md."""
    tou, oracle, flat = (baselines[k].usd_per_year for k in ("tou", "oracle", "flat"))
    out = []
    if expect:
        out += ["## What a good run shows", "", " ".join(expect.split()), ""]
    out += ["## What this run shows", ""]
    gap = False
    for group, v in lines.items():
        dc = figures[group]["data_cost_days"].text(",.0f", "never")
        first, last = v["deployed_first_window_usd_per_year"], v["deployed_last_window_usd_per_year"]
        p0, p1 = v["policy_first_usd_per_year"], v["policy_last_usd_per_year"]
        side = "below" if last < tou else "above"
        out.append(
            f"- {group}: deployed ${first:,.0f}/yr over its first {window} days and ${last:,.0f}/yr over its "
            f"last {window} ({side} TOU's ${tou:,.0f}; the oracle ${oracle:,.0f}, Flat ${flat:,.0f}); data cost: "
            f"{dc}{'' if dc == 'never' else ' real days'}. Its deterministic policy: ${p0:,.0f}/yr at its first "
            "evaluation, "
            f"${p1:,.0f}/yr at its last."
        )
        gap = gap or (last > tou and p1 < tou)
    if gap:
        out += [
            "",
            "Where the deployed cost is above TOU while the deterministic policy is below it, the gap is "
            "exploration, paid for: SAC deploys actions sampled around its policy, and the real office "
            "bills every one of them. The policy's cost (policy_vs_real_days.png) is what the controller "
            "would cost if it stopped exploring; the deployed cost (cost_vs_real_days.png) is what it cost.",
        ]
    return "\n".join(out) + "\n"


def seed_data_costs(trials: list[Trial]) -> dict[str, list[tuple[int, int | None]]]:
    """group -> (seed, data cost in real days; None: never below TOU) per trial, by seed: the
    data cost as the report's tables derive it (scoring.data_cost_days)."""
    from rllib_office.orchestration.scoring import data_cost_days

    out: dict[str, list[tuple[int, int | None]]] = {}
    for t in trials:
        dc = data_cost_days(t.deployed_cost(), float(t.summary["tou_usd_per_day"]), int(t.summary["window_days"]))
        out.setdefault(t.group, []).append((int(t.summary["seed"]), None if dc is None else int(dc)))
    return {g: sorted(v) for g, v in out.items()}


DIP_DAYS = "dip_days"  # in a fine-tuning's summary.json: the horizon of its dip (score.dip_days)


def seed_dips(trials: list[Trial]) -> dict[str, list[dict[str, Any]]]:
    """group -> per seed of every fine-tuning whose summary has a dip horizon: its pretrained
    policy (the first evaluation, $/day), its dip (scoring.dip) and the data cost, from the tables."""
    from rllib_office.orchestration.scoring import data_cost_days, dip

    out: dict[str, list[dict[str, Any]]] = {}
    for t in trials:
        w, cost = int(t.summary["window_days"]), t.deployed_cost()
        if DIP_DAYS not in t.summary or not len(t.evals) or len(cost) < w or int(t.summary[DIP_DAYS]) < w:
            continue
        within = int(t.summary[DIP_DAYS])
        first = float(t.evals["cost_usd"].iloc[0])
        d = dip(cost, first, w, within)
        out.setdefault(t.group, []).append(
            {
                "seed": int(t.summary["seed"]),
                "within_days": within,
                "first_eval_usd_per_day": first,
                "dip_usd_per_day": d.usd_per_day,
                "dip_peak_day": d.peak_day,
                "worst_window_usd_per_day": d.worst_usd_per_day,
                "data_cost_days": data_cost_days(cost, float(t.summary["tou_usd_per_day"]), w),
            }
        )
    return {g: sorted(v, key=lambda r: r["seed"]) for g, v in out.items()}


def dip_markdown(dips: dict[str, list[dict[str, Any]]], scenario: Scenario, baselines: dict) -> str:
    """`## The pretrained policies and the dip`: each fine-tuning's seeds, its pretrained policy
    (the first evaluation, before any update) against TOU, the dip above it within the horizon,
    where it peaks, and whether that worst window is above TOU; nothing without fine-tunings."""
    if not dips:
        return ""
    tou = baselines["tou"].usd_per_year
    horizon = next(iter(dips.values()))[0]

    def yr(usd_per_day: float) -> float:
        return float(annual_cost_usd(usd_per_day, scenario))

    per_day_yr = float(scenario.business_days_per_year)
    out = [
        "## The pretrained policies and the dip",
        "",
        f"Per seed: the pretrained policy's cost at its first evaluation (before any update), the dip (the "
        f"largest mean of a whole trailing window of the deployed cost above that, of the windows ending "
        f"within the first {horizon['within_days']:,} real days; 0: never above it), the day that window "
        f"ends, the worst window against TOU's ${tou:,.0f}/yr, and the data cost.",
        "",
        "| controller | seed | pretrained policy $/yr | dip $/yr | peak day | worst window $/yr | worst above TOU $/yr "
        "| data cost (real days) |",
        "|---|---:|---:|---:|---:|---:|---:|---:|",
    ]
    for group, rows in dips.items():
        for r in rows:
            worst = yr(r["worst_window_usd_per_day"])
            out.append(
                f"| {group} | {r['seed']} | {yr(r['first_eval_usd_per_day']):,.0f} | "
                f"{r['dip_usd_per_day'] * per_day_yr:,.0f} | {r['dip_peak_day']:,} | {worst:,.0f} | "
                f"{max(0.0, worst - tou):,.0f} | {_days(r['data_cost_days'])} |"
            )
    return "\n".join(out) + "\n"


def _days(dc: int | None) -> str:
    return "never" if dc is None else f"{dc:,}"


def _stating(quotes: list[Any], figure: int) -> str:
    """The paper's sentence that states `figure` (in its words or in the suite's reading of
    them), else its first, as ` ("words", where; the suite's reading: ...)`."""
    if not quotes:
        return ""
    spelled = (f"{figure:,}", str(figure))
    q = next((q for q in quotes if any(f in f"{q.text} {q.reading}" for f in spelled)), quotes[0])
    reading = f"; the suite's reading: {' '.join(q.reading.split())}" if q.reading else ""
    return f' ("{" ".join(q.text.split())}", {q.where}{reading})'


ROUND = 0.25  # the paper's data costs are round figures ("about 8,000 days"): a seed within 25% agrees


def paper_against_run_markdown(
    per_seed: dict[str, list[tuple[int, int | None]]], claims: dict[str, Any], real_days: dict[str, int]
) -> str:
    """`## The paper against this run`: for each controller whose data cost the paper states
    (`claims`: group -> its PaperFigures), the paper's words, this run's data cost seed by seed,
    and in how many seeds the two agree; for the others, their seeds alone. A claim of 0 days
    holds in a seed whose deployed cost is below TOU from its first window on; a claim of N > 0
    days in a seed within `ROUND` of N, or not below TOU in a run too short to reach N."""
    out = ["## The paper against this run", ""]
    for group, seeds in per_seed.items():
        shown = ", ".join(f"seed {s}: {_days(dc)}" for s, dc in seeds)
        claim = claims.get(group)
        n, days = len(seeds), real_days[group]
        if claim is None or claim.data_cost_days is None:
            out.append(f"- {group}: the paper has no data cost for it; here, per seed: {shown}.")
            continue
        said = claim.data_cost_days
        words = _stating(claim.quotes, said)
        never = any(dc is None for _, dc in seeds)
        if said == 0:
            agree = sum(dc == 0 for _, dc in seeds)
            why = (
                f"; in the other {n - agree} the deployed cost was above TOU's over some trailing window, and "
                "the data cost counts the days until it fell below to stay"
                + (f" (never: not within {days:,} days)" if never else "")
            )
        else:
            lo, hi = said * (1 - ROUND), said * (1 + ROUND)
            agree = sum((dc is None and days < hi) or (dc is not None and lo <= dc <= hi) for _, dc in seeds)
            sooner = sum(dc is not None and dc < lo for _, dc in seeds)
            later = n - agree - sooner
            parts = [f"{sooner} beat TOU sooner"] * bool(sooner) + [f"{later} later or never"] * bool(later)
            why = f"; {' and '.join(parts)} than the paper's {said:,} days give or take {ROUND:.0%}"
            if never and days < hi:
                why += f" (this run's {days:,} days cannot show the seeds that never got there doing so later)"
        out.append(
            f"- {group}: the paper, a data cost of {said:,} days{words}; here, per seed: {shown}. "
            f"It holds in {agree} of {n} seeds{why if agree < n else ''}."
        )
    return "\n".join(out) + "\n"
