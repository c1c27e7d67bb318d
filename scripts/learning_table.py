"""Prints a learning benchmark's tables from run folders: the first N real days of each run.

    python scripts/learning_table.py [--days N] [--markdown] [--plot DIR] ROOT [ROOT ...]

The report's figures (`rllib-office report`, orchestration/report/tables.py) for every run folder
under the ROOTs (each ROOT/*/summary.json: `train` runs, or a sweep's trial folders, kept ones
under docs/results/ included): one row per run, then one row per experiment with the mean ±
standard error over its seeds. `--days N` cuts every run's day table at its first N real days,
so runs of different lengths compare over the same days (a 10,000-day run's first 2,000 days
are the days a 2,000-day run of the same seed deploys: the runs are deterministic); the
summary-only columns (planning days, wall time: the whole run's) are left out then. A run whose
experiment and seed an earlier ROOT already gave is skipped (a sweep's Online SAC baseline
repeats another's). `--markdown` prints the tables as the docs quote them; `--plot DIR` draws
the report's two figures (deployed cost and policy against real days).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import pandas as pd

from rllib_office.orchestration.report.plot import plot_groups
from rllib_office.orchestration.report.tables import Trial, group_figures, trial_figures
from rllib_office.sim.baselines import all_baselines
from rllib_office.sim.scenario import load_scenario

COLUMNS = ("data_cost_days", "usd_per_year_at_100", "usd_per_year_at_1000", "converged_usd_per_year",
           "cumulative_regret_usd_at_1000", "planning_days", "wall_time_s")  # fmt: skip
WHOLE_RUN = ("planning_days", "wall_time_s")  # from the summary: the whole run's, whatever the cut
HEADERS = {  # the markdown tables' column names
    "data_cost_days": "data cost (real days)",
    "usd_per_year_at_100": "$/yr at day 100",
    "usd_per_year_at_1000": "$/yr at day 1,000",
    "converged_usd_per_year": "$/yr, last 100 days",
    "cumulative_regret_usd_at_1000": "regret by day 1,000 ($)",
    "planning_days": "planning days",
    "wall_time_s": "wall time (s)",
}


def load_trial(folder: Path, days_cut: int | None) -> Trial:
    """One finished run folder as the report's Trial, over its first `days_cut` real days when given."""
    s = json.loads((folder / "summary.json").read_text())
    days, evals = pd.read_parquet(folder / "days.parquet"), pd.read_parquet(folder / "evals.parquet")
    if days_cut is not None:
        days, evals = days[days["day"] < days_cut], evals[evals["day"] <= days_cut]
    return Trial(group=s["name"], kind=s["kind"], summary=s, days=days, evals=evals)


def load_trials(roots: list[Path], days_cut: int | None) -> tuple[list[Trial], int]:
    """The runs under `roots` in order (sorted within a root), each (experiment, seed) once;
    returns them and how many repeats were skipped."""
    trials, seen, skipped = [], set(), 0
    for root in roots:
        for folder in sorted(p.parent for p in root.glob("*/summary.json")):
            t = load_trial(folder, days_cut)
            key = (t.group, t.summary["seed"])
            if key in seen:
                skipped += 1
                continue
            seen.add(key)
            trials.append(t)
    return trials, skipped


def _rounded(v: float | None) -> int | None:
    return None if v is None else round(v)


def tables(trials: list[Trial], days_cut: int | None) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Per run and per experiment (mean ± s.e.): the report's figures over the cut."""
    scenario = load_scenario(trials[0].summary["scenario"])
    columns = [c for c in COLUMNS if days_cut is None or c not in WHOLE_RUN]
    rows = []
    for t in trials:
        figures = trial_figures(t, scenario)
        rows.append({"experiment": t.group, "seed": t.summary["seed"], **{c: _rounded(figures[c]) for c in columns}})
    runs = pd.DataFrame(rows, dtype=object)  # keeps None as None
    groups = pd.DataFrame.from_dict(
        {g: {c: f[c].text(missing="never") for c in columns} for g, f in group_figures(trials, scenario).items()},
        orient="index",
    )
    return runs, groups


def markdown(frame: pd.DataFrame, index: bool) -> list[str]:
    """A table as the docs quote it: `| a | b |` rows, thousands separated, None as never."""
    cells = frame.reset_index() if index else frame
    header = ["experiment" if index and c == "index" else HEADERS.get(c, str(c)) for c in cells.columns]

    def cell(v: object) -> str:
        if v is None:
            return "never"
        return f"{v:,}" if isinstance(v, int) else str(v)

    lines = ["| " + " | ".join(header) + " |", "|" + "---|" * len(header)]
    lines += ["| " + " | ".join(cell(v) for v in row) + " |" for row in cells.itertuples(index=False)]
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("roots", nargs="+", type=Path)
    parser.add_argument("--days", type=int, default=None, help="compare over each run's first N real days")
    parser.add_argument("--markdown", action="store_true", help="print the tables as markdown")
    parser.add_argument("--plot", type=Path, default=None, help="write the two figures into this folder")
    args = parser.parse_args()
    trials, skipped = load_trials(args.roots, args.days)
    if not trials:
        raise SystemExit(f"no finished run (*/summary.json) under {', '.join(map(str, args.roots))}")
    runs, groups = tables(trials, args.days)
    if args.markdown:
        print("\n".join(markdown(runs, index=False)), "", "\n".join(markdown(groups, index=True)), sep="\n")
    else:
        with pd.option_context("display.width", 250, "display.max_columns", 30):
            print(runs.to_string(index=False), "", groups.to_string(), sep="\n")
    if args.plot is not None:
        scenario = load_scenario(trials[0].summary["scenario"])
        baselines = all_baselines(scenario)
        for curve, name in (("deployed", "cost_vs_real_days.png"), ("policy", "policy_vs_real_days.png")):
            print(plot_groups(trials, scenario, baselines, args.plot / name, curve, "annual cost against real days"))
    s = trials[0].summary
    cut = f"each run's first {args.days} real days; " if args.days else ""
    print(
        f"\n{cut}{skipped} repeated runs skipped; TOU {s['tou_usd_per_year']:,.0f} $/yr, oracle "
        f"{s['oracle_usd_per_year']:,.0f} $/yr; data cost on a trailing {s['window_days']}-day mean of the "
        f"deployed cost; scenario {s['scenario']} (source: {s['source']})"
    )


if __name__ == "__main__":
    main()
