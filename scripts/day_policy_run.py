"""A day-policy experiment (composite_bo, model_predictive, a black-box kind) run in-process,
without Ray or Tune, into a run folder `rllib-office report` reads (experiment.json,
days.parquet, evals.parquet, summary.json): for a machine too loaded for Ray to start.

    python scripts/day_policy_run.py EXPERIMENT --out DIR [--set FIELD=VALUE ...]

The controller is the one `rllib-office train` builds (the registry's), run for the schedule's
iterations; its final checkpoint is written under DIR/final and the folder finished as `train`
finishes it (training.train.finish_run). A progress line per iteration.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

from rllib_office.config_files import parse_sets
from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.orchestration.training.controllers import build_controller
from rllib_office.orchestration.training.resolve import EXPERIMENT_FILE, resolve
from rllib_office.orchestration.training.schedule import schedule
from rllib_office.orchestration.training.train import finish_run


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("experiment")
    ap.add_argument("--out", required=True, type=Path)
    ap.add_argument("--set", dest="sets", action="append", default=[])
    a = ap.parse_args()
    exp = load_experiment(a.experiment, parse_sets(a.sets) if a.sets else {})
    run = resolve(exp)
    a.out.mkdir(parents=True, exist_ok=False)  # a run folder is never overwritten
    (a.out / EXPERIMENT_FILE).write_text(json.dumps(exp.model_dump(mode="json"), indent=2))
    s = schedule(run)
    controller = build_controller(run)
    start = time.time()
    result: dict = {}
    while not result or result[s.key] < s.stop_at:
        result = controller.train()
        shown = {k: round(v, 2) for k, v in result.items() if isinstance(v, float)}
        print(f"{result[s.key]}/{s.stop_at} {s.unit}s {time.time() - start:.0f}s {shown}", flush=True)
    ckpt = a.out / "final"
    ckpt.mkdir()
    controller.save_checkpoint(str(ckpt))
    controller.stop()
    summary = finish_run(run, a.out, ckpt, time.time() - start)
    keys = ("data_cost_days", "regret_usd", "final_usd_per_day", "oracle_usd_per_day", "tou_usd_per_day")
    print(json.dumps({k: summary.get(k) for k in keys}))


if __name__ == "__main__":
    main()
