"""Plain-text tables for the terminal (Markdown tables for reports live with the reports)."""

from __future__ import annotations

from rllib_office.sim.baselines import BaselineResult
from rllib_office.sim.scenario import Scenario


def baselines_table(scenario: Scenario, results: dict[str, BaselineResult]) -> str:
    """One scenario's baselines, a row each; the oracle's search method below."""
    head = f"{'scenario ' + scenario.name:<28}{'$/day':>10}{'$/yr':>11}{'kWh/day':>10}{'kg CO2/yr':>11}"
    lines = [head, "-" * len(head)]
    for name, r in results.items():
        lines.append(
            f"{name:<28}{r.usd_per_day:>10.2f}{r.usd_per_year:>11,.0f}{r.kwh_per_day:>10.1f}{r.co2_kg_per_year:>11,.0f}"
        )
    oracle = results.get("oracle")
    if oracle is not None:
        lines.append(f"oracle: {oracle.search['method']}, {oracle.search['evaluations']:,} evaluations")
        lines.append("oracle points: [" + ", ".join(f"{p:.2f}" for p in oracle.points or []) + "]")
    lines.append(
        f"$/yr: {scenario.business_days_per_year} business days; the Social Game's "
        f"${scenario.social_game_usd_per_year:,.0f}/yr for TOU and Oracle, not Flat "
        f"(source: {scenario.source})."
    )
    return "\n".join(lines) + "\n"
