"""Per-run figures of day-policy run folders against issue 25's goal: data cost, regret by days
250 and 1,000, the trailing 100-day mean $/day at days 250 and 1,000 (and its excess over the
oracle), and the mean ms per plan (the run's last progress line, `plan_ms_mean`, where the
folder keeps `progress.log`). Markdown rows, one per folder.

    python scripts/day_run_scores.py docs/results/model_predictive_runs/prior_ol2021_s*
"""

import ast
import json
import sys
from pathlib import Path

import pandas as pd

from rllib_office.orchestration.scoring import data_cost_days, trailing_mean

DAYS = (250, 1000)


def _plan_ms(run: Path) -> str:
    log = run / "progress.log"
    if not log.exists():
        return ""
    lines = [ln for ln in log.read_text().splitlines() if "plan_ms_mean" in ln]
    return f"{ast.literal_eval(lines[-1][lines[-1].index('{') :])['plan_ms_mean']:.0f}" if lines else ""


def _at(values, day: int, fmt: str) -> str:
    return fmt.format(values[day - 1]) if len(values) >= day else ""


HEAD = "| run | seed | data cost (days) | regret by 250 / 1,000 | trailing $/day at 250 / 1,000 (over the oracle) |"
print(HEAD + " ms per plan |")
print("|---|---:|---:|---:|---:|---:|")
for run in map(Path, sys.argv[1:]):
    s = json.loads((run / "summary.json").read_text())
    cost = pd.read_parquet(run / "days.parquet")["cost_usd"].to_numpy(float)
    oracle, w = s["oracle_usd_per_day"], s["window_days"]
    dc = data_cost_days(cost, s["tou_usd_per_day"], w)
    regret = (cost - oracle).cumsum()
    tm = trailing_mean(cost, w)
    over = [
        f"{_at(tm, d, '{:.2f}')} ({100 * (tm[d - 1] / oracle - 1):+.1f}%)" if len(tm) >= d else "" for d in (250, 1000)
    ]
    reg = " / ".join(_at(regret, d, "${:,.0f}") for d in (250, 1000))
    print(
        f"| {run.name} | {s['seed']} | {'never' if dc is None else dc} | {reg} | {' / '.join(over)} | {_plan_ms(run)} |"
    )
