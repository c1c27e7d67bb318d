"""Plain-text tables for the terminal (Markdown tables for reports live with the reports)."""

from __future__ import annotations

from rllib_office.sim.baselines import BaselineResult
from rllib_office.sim.scenario import Scenario

TIE_USD_PER_DAY = 0.005  # an oracle within half a cent a day of TOU is TOU's cost, printed the same


def _why_tou_is_optimal(scenario: Scenario) -> str:
    """The one line a newcomer needs when the oracle's row repeats TOU's (the `paper` office)."""
    from rllib_office.sim.responses import ORDER_ONLY

    if scenario.response in ORDER_ONLY:
        return f"oracle = TOU: {scenario.response} workers follow only the points' order, and TOU's is the cheapest"
    return "oracle = TOU: the search found no points cheaper than TOU's on this office."


def baselines_table(scenario: Scenario, results: dict[str, BaselineResult]) -> str:
    """One scenario's baselines, a row each; the oracle's search method below."""
    noisy = any(r.realized_usd_per_day is not None for r in results.values())
    head = f"{'scenario ' + scenario.name:<28}{'$/day':>10}{'$/yr':>11}{'kWh/day':>10}{'kg CO2/yr':>11}"
    head += f"{'realized $/day':>22}" if noisy else ""
    lines = [head, "-" * len(head)]
    for name, r in results.items():
        line = (
            f"{name:<28}{r.usd_per_day:>10.2f}{r.usd_per_year:>11,.0f}{r.kwh_per_day:>10.1f}{r.co2_kg_per_year:>11,.0f}"
        )
        if r.realized_usd_per_day is not None:
            line += f"{r.realized_usd_per_day:>14.2f} ± {r.realized_se_usd_per_day:.2f}"
        lines.append(line)
    oracle = results.get("oracle")
    if oracle is not None:
        lines.append(f"oracle: {oracle.search['method']}, {oracle.search['evaluations']:,} evaluations")
        half = oracle.search.get("best_with_half_the_starts_usd_per_day")
        if half is not None:
            lines.append(
                f"more search: best with half the starts ${half:.4f}/day; the second half improved it by "
                f"${oracle.search['improvement_from_second_half_usd_per_day']:.4f}/day"
            )
        if oracle.points:
            lines.append("oracle points: [" + ", ".join(f"{p:.2f}" for p in oracle.points) + "]")
        tou = results.get("tou")
        if tou is not None and oracle.usd_per_day > tou.usd_per_day - TIE_USD_PER_DAY:
            lines.append(_why_tou_is_optimal(scenario))
    if noisy:
        lines.append(
            "$/day etc.: the expected day (exact); realized: the mean ± standard error of "
            f"{oracle.search['settings']['realized_days']:,} seeded days (seed {oracle.search['settings']['seed']})."
        )
    if oracle is not None and "per_profile" in oracle.search:
        lines += _profiles_table(oracle.search["per_profile"], results)
    lines.append(
        f"$/yr: {scenario.business_days_per_year} business days + the Social Game's "
        f"${scenario.social_game_usd_per_year:,.0f}/yr (not Flat's); source: {scenario.source}"
    )
    return "\n".join(lines) + "\n"


def _profiles_table(rows: list[dict], results: dict[str, BaselineResult]) -> list[str]:
    """A tariff catalogue's $/day per profile (the table above holds their means)."""
    names = ["tou", "flat", "oracle", "best_fixed"]
    head = f"{'profile':<9}{'peak $/kWh':>11}{'off $/kWh':>10}{'peak at':>8}" + "".join(f"{n:>11}" for n in names)
    lines = ["", "$/day per profile (the rows above are their means over the catalogue):", head, "-" * len(head)]
    for row in rows:
        g = row["tariff"]
        start = max(range(len(g)), key=lambda h: (g[h], -h))
        lines.append(
            f"{row['profile']:<9}{max(g):>11.3f}{min(g):>10.3f}{start:>8}" + "".join(f"{row[n]:>11.2f}" for n in names)
        )
    fixed = results.get("best_fixed")
    if fixed is not None and fixed.points:
        gap = fixed.usd_per_day - results["oracle"].usd_per_day
        lines.append("best fixed points: [" + ", ".join(f"{p:.2f}" for p in fixed.points) + "]")
        lines.append(f"reading the day's prices is worth ${gap:.2f}/day over the best fixed points vector")
    return lines
