"""The issue-14 figures of the black-box controllers, run in-process (no Ray, seconds each).

    python scripts/blackbox_days.py [--days 250] [--seeds 0 1 2] [--set FIELD=VALUE ...] KIND [KIND ...]

Each KIND is an experiment in tune_configs/experiments/ (cmaes, tpe, gp, random_search); its
`BlackBoxController` deploys `--days` real days (the same code `rllib-office train` runs) and
this prints, per seed: the mean deployed cost over days 100 to the end and over the last 100, the best day found, the
day it was found, and the incumbent's evaluation at the end, in $/day beside TOU and the oracle.
"""

from __future__ import annotations

import argparse

import numpy as np

from rllib_office.blackbox.controller import BlackBoxController
from rllib_office.config_files import parse_sets
from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.paths import CONFIG_DIR
from rllib_office.sim.baselines import all_baselines
from rllib_office.sim.scenario import load_scenario


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("kinds", nargs="+")
    ap.add_argument("--days", type=int, default=250)
    ap.add_argument("--seeds", type=int, nargs="+", default=[0, 1, 2])
    ap.add_argument("--set", dest="sets", action="append", default=[])
    a = ap.parse_args()
    print("| controller | seed | deployed $/day, days 100-end | last 100 | best day (on day) | incumbent evaluated |")
    print("|---|---:|---:|---:|---:|---:|")
    base = None
    for kind in a.kinds:
        for seed in a.seeds:
            over = parse_sets(a.sets) if a.sets else {}
            over = {**over, "seed": seed, "blackbox": {**over.get("blackbox", {}), "real_days": a.days}}
            exp = load_experiment(CONFIG_DIR / "experiments" / f"{kind}.yaml", over)
            base = base or all_baselines(load_scenario(exp.scenario, **exp.scenario_overrides))
            c = BlackBoxController(exp)
            for _ in range(a.days // exp.blackbox.days_per_iteration):
                c.train()
            cost = c.day_log.frame()["cost_usd"].to_numpy()
            ev = c.eval_log.frame()["cost_usd"].iloc[-1]
            best = int(np.argmin(cost))
            deployed = f"{cost[100:].mean():.2f} | {cost[-100:].mean():.2f}"
            print(f"| {kind} | {seed} | {deployed} | {cost[best]:.2f} ({best}) | {ev:.2f} |")
    print(f"\nTOU {base['tou'].usd_per_day:.2f} $/day, Flat {base['flat'].usd_per_day:.2f}, "
          f"oracle {base['oracle'].usd_per_day:.2f}")  # fmt: skip


if __name__ == "__main__":
    main()
