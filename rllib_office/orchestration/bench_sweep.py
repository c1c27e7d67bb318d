"""The wall time of a whole sweep (e.g. paper_figure), extrapolated from a measured fraction.

Run the full sweep's experiments on fewer real days and seeds (`--set grid.seed=[0]
--set overrides.online.real_days=1000`), then this reads each trial's result.json (Tune's
time_total_s against real days, one row per iteration): a trial's time is a fixed part (the
time before its first update: Algorithm build, learning_starts days, a planning model's fit)
plus a rate per real day, fitted by least squares on the second half of its rows (steady
state). The full sweep's time is the sum over its trials of fixed + rate x real days, divided
by its concurrency (trials run `max_concurrent_trials` at a time on the same cores as the
measurement), times the fraction's own overhead factor (its wall time from the first trial's
start to the last result, over the sum of its trials' training time / concurrency: trial
setup, scheduling), plus the pretraining when the sweep has to train it.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rllib_office.orchestration.sweep_config import ResolvedSweep


@dataclass(frozen=True)
class TrialRate:
    experiment: str
    fixed_s: float
    s_per_day: float
    measured_days: int
    measured_s: float


def overhead_factor(fraction_dir: Path, concurrency: int) -> float:
    """The fraction's wall time over its trials' summed training time / concurrency."""
    starts, ends, train = [], [], 0.0
    for t in json.loads((fraction_dir / "trials.json").read_text()):
        rows = [json.loads(line) for line in (fraction_dir / t["trial"] / "result.json").read_text().splitlines()]
        first, last = rows[0], rows[-1]
        starts.append(first["timestamp"] - first["time_this_iter_s"])
        ends.append(last["timestamp"])
        train += last["time_total_s"]
    return (max(ends) - min(starts)) / (train / concurrency)


def trial_rates(fraction_dir: Path) -> dict[str, TrialRate]:
    """Experiment name -> its fitted time model (the mean over its trials in the fraction)."""
    from rllib_office.rl.sac import REAL_DAYS

    per: dict[str, list[TrialRate]] = {}
    for t in json.loads((fraction_dir / "trials.json").read_text()):
        rows = [json.loads(line) for line in (fraction_dir / t["trial"] / "result.json").read_text().splitlines()]
        days = np.array([r[REAL_DAYS] for r in rows], float)
        secs = np.array([r["time_total_s"] for r in rows], float)
        half = len(rows) // 2
        slope, intercept = np.polyfit(days[half:], secs[half:], 1)
        rate = TrialRate(t["experiment"], float(intercept), float(slope), int(days[-1]), float(secs[-1]))
        per.setdefault(t["experiment"], []).append(rate)
    return {
        name: TrialRate(name, *(float(np.mean([getattr(r, f) for r in rs])) for f in ("fixed_s", "s_per_day")),
                        int(np.mean([r.measured_days for r in rs])), float(np.mean([r.measured_s for r in rs])))
        for name, rs in per.items()
    }  # fmt: skip


def extrapolate(full: ResolvedSweep, fraction_dir: Path, pretrain_s: float = 0.0) -> dict:
    """The full sweep's predicted wall time (s), and what it is made of."""
    from rllib_office.orchestration.experiment import Experiment

    rates = trial_rates(fraction_dir)
    seeds = full.trials // len(full.experiments)
    trial_s = {}
    for name, data in full.experiments.items():
        r = rates[name]
        days = Experiment.model_validate(data).online.real_days
        trial_s[name] = r.fixed_s + r.s_per_day * days
    total_trial_s = sum(trial_s.values()) * seeds
    factor = overhead_factor(fraction_dir, full.sweep.max_concurrent_trials)
    wall = factor * total_trial_s / full.sweep.max_concurrent_trials + pretrain_s
    return {
        "sweep": full.sweep.name,
        "trials": full.trials,
        "concurrency": full.sweep.max_concurrent_trials,
        "per_trial_s": trial_s,
        "rates": {n: vars(r) for n, r in rates.items()},
        "overhead_factor": factor,
        "pretrain_s": pretrain_s,
        "wall_s": wall,
    }
