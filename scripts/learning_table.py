"""Prints a learning benchmark's tables from its run folders (scripts/bench_learning.sh, bench_dagger.sh).

    python scripts/learning_table.py [--days N] [--plot DIR] ROOT [ROOT ...]

The report's figures (`rllib-office report`, orchestration/report/tables.py) for plain `train`
run folders (each ROOT/*/summary.json): one row per run, then one row per experiment with the
mean ± standard error over its seeds. `--days N` cuts every run's day table at its first N real
days, so runs of different lengths are compared over the same days. `--plot DIR` draws the
report's two figures (deployed cost and policy against real days).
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


def load_trial(folder: Path, days_cut: int | None) -> Trial:
    """One finished run folder as the report's Trial, over its first `days_cut` real days when given."""
    s = json.loads((folder / "summary.json").read_text())
    days, evals = pd.read_parquet(folder / "days.parquet"), pd.read_parquet(folder / "evals.parquet")
    if days_cut is not None:
        days, evals = days[days["day"] < days_cut], evals[evals["day"] <= days_cut]
    return Trial(group=s["name"], kind=s["kind"], summary=s, days=days, evals=evals)


def _rounded(v: float | None) -> int | None:
    return None if v is None else round(v)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("roots", nargs="+", type=Path)
    parser.add_argument("--days", type=int, default=None, help="compare over each run's first N real days")
    parser.add_argument("--plot", type=Path, default=None, help="write the two figures into this folder")
    args = parser.parse_args()
    folders = sorted(p.parent for root in args.roots for p in root.glob("*/summary.json"))
    if not folders:
        raise SystemExit(f"no finished run (*/summary.json) under {', '.join(map(str, args.roots))}")
    trials = [load_trial(f, args.days) for f in folders]
    s = trials[0].summary
    scenario = load_scenario(s["scenario"])
    rows = []
    for t in trials:
        figures = trial_figures(t, scenario)
        rows.append({"experiment": t.group, "seed": t.summary["seed"], **{c: _rounded(figures[c]) for c in COLUMNS}})
    runs = pd.DataFrame(rows, dtype=object)  # keeps None as None
    groups = pd.DataFrame.from_dict(
        {g: {c: f[c].text(missing="never") for c in COLUMNS} for g, f in group_figures(trials, scenario).items()},
        orient="index",
    )
    with pd.option_context("display.width", 250, "display.max_columns", 30):
        print(runs.to_string(index=False))
        print()
        print(groups.to_string())
    if args.plot is not None:
        baselines = all_baselines(scenario)
        for curve, name in (("deployed", "cost_vs_real_days.png"), ("policy", "policy_vs_real_days.png")):
            print(plot_groups(trials, scenario, baselines, args.plot / name, curve, "annual cost against real days"))
    print(
        f"\nTOU {s['tou_usd_per_year']:,.0f} $/yr, oracle {s['oracle_usd_per_year']:,.0f} $/yr; data cost on a "
        f"trailing {s['window_days']}-day mean of the deployed cost; scenario {s['scenario']} (source: {s['source']})"
    )


if __name__ == "__main__":
    main()
