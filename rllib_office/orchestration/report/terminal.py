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


TERMINAL_COLUMNS = 100  # what the terminal's tables fit; results.md keeps every column
COMPACT = (  # figure key, header: the few figures a reader scans first (results.md has them all)
    ("data_cost_days", "data cost (days)"),
    ("usd_per_year_at_1000", "$/yr at 1,000 d"),
    ("converged_usd_per_year", "converged $/yr"),
    ("regret_usd_per_year", "regret $/yr"),
)


def _stat_text(stat: dict, missing: str = "") -> str:
    """A results.json figure as `mean ± sem`, with how many seeds had none (e.g. "2 never")."""
    mean, sem, gone = stat["mean"], stat["sem"], stat["missing"]
    if mean is None:
        return missing if gone else ""
    text = f"{mean:,.0f}" + (f" ± {sem:,.0f}" if sem else "")
    return text + (f", {gone} {missing or 'none'}" if gone else "")


def results_table(numbers: dict) -> str:
    """A report's results.json as a table that fits TERMINAL_COLUMNS: a row per group and the
    TOU and oracle rows, only the columns some group has a figure for (a 2,000-day sweep has no
    4,000-day column); a sweep over several offices gets a table per office."""
    if "groups" not in numbers:  # keyed by office
        return "\n".join(f"{office}\n{results_table(n)}" for office, n in numbers.items())
    groups = numbers["groups"]
    cols = [(k, h) for k, h in COMPACT if any(g[k]["mean"] is not None or g[k]["missing"] for g in groups.values())]
    rows = [
        [name, str(g["real_days"]["n"] + g["real_days"]["missing"])]
        + [_stat_text(g[k], "never" if k == "data_cost_days" else "") for k, _ in cols]
        for name, g in groups.items()
    ]
    for base in ("tou", "oracle"):
        b = numbers["baselines"][base]
        rows.append(
            [base.upper(), ""] + [f"{b['usd_per_year']:,.0f}" if k == "converged_usd_per_year" else "" for k, _ in cols]
        )
    head = ["controller", "seeds", *(h for _, h in cols)]
    widths = [max(len(r[i]) for r in [head, *rows]) for i in range(len(head))]
    room = TERMINAL_COLUMNS - sum(widths[1:]) - 2 * (len(head) - 1)
    widths[0] = max(12, min(widths[0], room))

    def line(cells: list[str]) -> str:
        cells = [cells[0].ljust(widths[0]), *(c.rjust(w) for c, w in zip(cells[1:], widths[1:], strict=True))]
        return "  ".join(cells).rstrip()

    out = [line(head), "-" * len(line(head))]
    for r in rows:  # a name too long for its column gets a line of its own, its figures below it
        out += [r[0], line(["", *r[1:]])] if len(r[0]) > widths[0] else [line(r)]
    return "\n".join(out) + "\n"


def run_summary_text(summary: dict, where: str) -> str:
    """What `rllib-office train` prints at its end: a finished run's scores in words, and where
    its tables are (summary.json holds every figure)."""
    name, office = summary["name"], summary["scenario"]
    lines = [
        f"{name} (seed {summary['seed']}) on {office}: {summary['real_days']:,} real days, "
        f"{summary['simulated_days']:,} simulated days, {summary['wall_time_s'] / 60:.1f} min"
    ]
    tou, oracle = summary["tou_usd_per_year"], summary["oracle_usd_per_year"]
    if "final_usd_per_year" in summary:
        dc, w = summary.get("data_cost_days"), summary["window_days"]
        lines.append(
            f"data cost: {dc:,} real days (until the trailing {w}-day mean cost stayed below TOU's)"
            if dc is not None
            else f"data cost: never: the trailing {w}-day mean cost did not stay below TOU's"
        )
        final = summary["final_usd_per_year"]
        side = "below" if final < tou else "above"
        lines.append(
            f"deployed, last {w} days: ${final:,.0f}/yr: ${abs(tou - final):,.0f} {side} TOU's ${tou:,.0f}, "
            f"${final - oracle:,.0f} above the oracle's ${oracle:,.0f}"
        )
    if summary.get("eval_final_usd_per_year") is not None:
        lines.append(f"deterministic policy, last evaluation: ${summary['eval_final_usd_per_year']:,.0f}/yr")
    lines.append(f"tables in {where}: days.parquet (every real day), evals.parquet, summary.json (every figure)")
    lines.append(f"figures and results.md: rllib-office report {where}")
    return "\n".join(lines) + "\n"
