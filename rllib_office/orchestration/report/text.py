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
