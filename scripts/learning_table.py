"""Prints a learning benchmark's tables from its run folders (scripts/bench_learning.sh, bench_dagger.sh).

    python scripts/learning_table.py [--days N] [--plot DIR] ROOT [ROOT ...]

One row per run (each ROOT/*/summary.json), then one row per experiment: the mean and the
standard error of the mean over its seeds. `--days N` cuts every run's day table at its first N
real days, so runs of different lengths are compared over the same days. `--plot DIR` draws the
report's two figures (deployed cost and policy against real days, mean ± s.e. per experiment).
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pandas as pd

from rllib_office.orchestration.scoring import data_cost_days
from rllib_office.sim.kpi import annual_cost_usd
from rllib_office.sim.scenario import load_scenario


def run_row(folder: Path, days_cut: int | None) -> dict:
    """The figures of one finished run, over its first `days_cut` real days when given."""
    s = json.loads((folder / "summary.json").read_text())
    scenario = load_scenario(s["scenario"])
    days = pd.read_parquet(folder / "days.parquet")
    evals = pd.read_parquet(folder / "evals.parquet")
    if days_cut is not None:
        days = days[days["day"] < days_cut]
        evals = evals[evals["day"] <= days_cut]
    cost = days["cost_usd"].to_numpy()
    half = len(cost) // 2

    def per_year(usd_per_day: float) -> int:
        return round(float(annual_cost_usd(usd_per_day, scenario)))

    return {
        "experiment": s["name"],
        "seed": s["seed"],
        "real_days": len(cost),
        "planning_days": s.get("planning_days", 0),
        "data_cost": data_cost_days(cost, s["tou_usd_per_day"], s["window_days"]),
        "deployed_first100_$yr": per_year(cost[:100].mean()),
        "deployed_2nd_half_$yr": per_year(cost[half:].mean()),
        "deployed_last100_$yr": per_year(cost[-100:].mean()),
        "policy_final_$yr": per_year(evals["cost_usd"].iloc[-1]),
        "policy_best_$yr": per_year(evals["cost_usd"].min()),
        "first_policy_below_tou_day": _first_below(evals, s["tou_usd_per_day"]),
        "wall_s": round(s["wall_time_s"]),
    }


def _first_below(evals: pd.DataFrame, tou: float) -> int | None:
    below = np.flatnonzero(evals["cost_usd"].to_numpy() < tou)
    return int(evals["day"].iloc[below[0]]) if len(below) else None


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("roots", nargs="+", type=Path)
    parser.add_argument("--days", type=int, default=None, help="compare over each run's first N real days")
    parser.add_argument("--plot", type=Path, default=None, help="write the two figures into this folder")
    args = parser.parse_args()
    folders = sorted(p.parent for root in args.roots for p in root.glob("*/summary.json"))
    if not folders:
        raise SystemExit(f"no finished run (*/summary.json) under {', '.join(map(str, args.roots))}")
    runs = pd.DataFrame([run_row(f, args.days) for f in folders], dtype=object)  # keeps None as None
    with pd.option_context("display.width", 250, "display.max_columns", 30):
        print(runs.to_string(index=False))
        print()
        print(_group_table(runs).to_string())
    s = json.loads((folders[0] / "summary.json").read_text())
    if args.plot is not None:
        _plot(folders, args.days, args.plot)
    print(
        f"\nTOU {s['tou_usd_per_year']:,.0f} $/yr, oracle {s['oracle_usd_per_year']:,.0f} $/yr; data cost on a "
        f"trailing {s['window_days']}-day mean of the deployed cost; scenario {s['scenario']} (source: {s['source']})"
    )


def _group_table(runs: pd.DataFrame) -> pd.DataFrame:
    """Mean ± s.e. over seeds for each numeric column; data cost as the per-seed list."""
    rows = {}
    for name, group in runs.groupby("experiment", sort=False):
        row: dict[str, str] = {"seeds": str(len(group))}
        for column in group.columns.drop(["experiment", "seed"]):
            values = group[column].tolist()
            if column == "data_cost" or any(v is None for v in values):
                row[column] = "/".join("never" if v is None else str(v) for v in values)
                continue
            v = np.asarray(values, float)
            se = v.std(ddof=1) / np.sqrt(len(v)) if len(v) > 1 else float("nan")
            row[column] = f"{v.mean():,.0f} ± {se:,.0f}"
        rows[name] = row
    return pd.DataFrame.from_dict(rows, orient="index")


def _plot(folders: list[Path], days_cut: int | None, out: Path) -> None:
    """The report's figures (rllib-office report) for plain run folders, one group per experiment."""
    from rllib_office.orchestration.report.plot import plot_groups
    from rllib_office.orchestration.report.tables import Trial
    from rllib_office.sim.baselines import all_baselines

    trials = []
    for folder in folders:
        s = json.loads((folder / "summary.json").read_text())
        days, evals = pd.read_parquet(folder / "days.parquet"), pd.read_parquet(folder / "evals.parquet")
        if days_cut is not None:
            days, evals = days[days["day"] < days_cut], evals[evals["day"] <= days_cut]
        trials.append(Trial(group=s["name"], kind=s["kind"], summary=s, days=days, evals=evals))
    scenario = load_scenario(trials[0].summary["scenario"])
    baselines = all_baselines(scenario)
    title = "annual cost against real days"
    for curve, name in (("deployed", "cost_vs_real_days.png"), ("policy", "policy_vs_real_days.png")):
        print(plot_groups(trials, scenario, baselines, out / name, curve, title))


if __name__ == "__main__":
    main()
