"""Prints the learning benchmark's table from its run folders (scripts/bench_learning.sh)."""

from __future__ import annotations

import json
import sys
from pathlib import Path

import numpy as np
import pandas as pd

from rllib_office.sim.kpi import annual_cost_usd
from rllib_office.sim.scenario import load_scenario


def main(root: Path) -> None:
    rows = []
    for summary in sorted(root.glob("*/summary.json")):
        s = json.loads(summary.read_text())
        scenario = load_scenario(s["scenario"])
        days = pd.read_parquet(summary.parent / "days.parquet")
        evals = pd.read_parquet(summary.parent / "evals.parquet")
        first100 = float(annual_cost_usd(days["cost_usd"].iloc[:100].mean(), scenario))
        rows.append(
            {
                "run": summary.parent.name,
                "real_days": s["real_days"],
                "sim_days": s["simulated_days"],
                "data_cost": s["data_cost_days"],
                "deployed_first100_$yr": round(first100),
                "deployed_final_$yr": round(s["final_usd_per_year"]),
                "policy_day0_$yr": round(s["eval_first_usd_per_year"]),
                "policy_final_$yr": round(s["eval_final_usd_per_year"]),
                "policy_best_$yr": round(s["eval_best_usd_per_year"]),
                "first_policy_below_tou_day": _first_below(evals, s["tou_usd_per_day"]),
                "wall_s": round(s["wall_time_s"]),
            }
        )
    table = pd.DataFrame(rows)
    print(table.to_string(index=False))
    s = json.loads(next(root.glob("*/summary.json")).read_text())
    print(f"TOU {s['tou_usd_per_year']:,.0f} $/yr, oracle {s['oracle_usd_per_year']:,.0f} $/yr; "
          f"window {s['window_days']} days; scenario {s['scenario']} (source: {s['source']})")


def _first_below(evals: pd.DataFrame, tou: float) -> int | None:
    below = np.flatnonzero(evals["cost_usd"].to_numpy() < tou)
    return int(evals["day"].iloc[below[0]]) if len(below) else None


if __name__ == "__main__":
    main(Path(sys.argv[1]))
