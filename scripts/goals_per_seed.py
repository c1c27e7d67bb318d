"""Per-seed figures of a kept sweep against the future-work goals: data cost, mean deployed
$/day over days 100-249, trailing 100-day mean at day 1,000 (markdown rows, one per controller).

    python scripts/goals_per_seed.py docs/results/future_work
"""

import json
import sys
from collections import defaultdict
from pathlib import Path

import pandas as pd

from rllib_office.orchestration.scoring import data_cost_days, trailing_mean
from rllib_office.sim.baselines import all_baselines
from rllib_office.sim.scenario import load_scenario

root = Path(sys.argv[1])
rows = defaultdict(dict)
for t in sorted(root.glob("*/trial.json")):
    info = json.loads(t.read_text())
    exp = json.loads((t.parent / "experiment.json").read_text())
    sc = load_scenario(exp["scenario"], **exp.get("scenario_overrides", {}))
    tou = all_baselines(sc)["tou"].usd_per_day
    cost = pd.read_parquet(t.parent / "days.parquet")["cost_usd"].to_numpy(float)
    dc = data_cost_days(cost, tou, 100)
    tm = trailing_mean(cost, 100)
    at_1000 = f"{tm[999]:.2f}" if len(tm) >= 1000 else ""
    rows[info["group"]][info["seed"]] = ("never" if dc is None else f"{dc:,}", f"{cost[100:250].mean():.2f}", at_1000)
for g, seeds in rows.items():
    ks = sorted(seeds)
    cols = [" / ".join(seeds[k][i] for k in ks) for i in range(3)]
    print(f"| {g} (seeds {ks[0]}-{ks[-1]}) | {cols[0]} | {cols[1]} | {cols[2]} |")
