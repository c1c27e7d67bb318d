"""The wall time of a whole sweep (e.g. paper_figure), extrapolated from a measured fraction.

Run the full sweep's experiments on fewer real days and seeds (`--set grid.seed=[0]
--set overrides.online.real_days=2000`), then this reads each trial's result.json (finished or
still running): Tune's time_total_s against real and planning-model days, one row per
iteration. A trial's time is what it measured up to its steady start (the replay's warm-up, a
planning model's data days and fit), plus seconds per day trained on (real or planning: each
gets `updates_per_day` updates, and the learner is the bottleneck) fitted by least squares on
the rows after it, times the days the full trial adds (its planning days from the DAgger
schedule). The full sweep's time is the sum over its trials, divided
by its concurrency (trials run `max_concurrent_trials` at a time on the same cores as the
measurement), times the fraction's own overhead factor (its wall time from the first trial's
start to the last result, over the sum of its trials' training time / concurrency: trial
setup, scheduling), plus the pretraining when the sweep has to train it.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from rllib_office.errors import ConfigError
from rllib_office.orchestration.config.experiment import Experiment
from rllib_office.orchestration.config.sweep import ResolvedSweep
from rllib_office.orchestration.training.tune_files import RESULT_FILE, read_results
from rllib_office.planning.schedule import BlendSchedule


def _trials(fraction_dir: Path) -> list[tuple[str, list[dict]]]:
    """(experiment name, result rows) of every trial that reported, finished or not (Tune's files)."""
    out = []
    for params in sorted(fraction_dir.glob("*/params.json")):
        rows = read_results(params.parent / RESULT_FILE)  # a running trial's last line may be half written
        if len(rows) >= 4:
            out.append((json.loads(params.read_text())["experiment"], rows))
    return out


def overhead_factor(fraction_dir: Path, concurrency: int) -> float:
    """The fraction's wall time over its trials' summed training time / concurrency."""
    starts, ends, train = [], [], 0.0
    for _, rows in _trials(fraction_dir):
        first, last = rows[0], rows[-1]
        starts.append(first["timestamp"] - first["time_this_iter_s"])
        ends.append(last["timestamp"])
        train += last["time_total_s"]
    return (max(ends) - min(starts)) / (train / concurrency)


def planning_days(exp: Experiment) -> int:
    """The planning-model days a DAgger run of `exp` samples in all (its BlendSchedule); 0 without one."""
    plan = getattr(exp, "planning", None)
    if plan is None or exp.online is None:
        return 0
    schedule = BlendSchedule(float(plan.initial_ratio), float(plan.decay))
    t = exp.online.days_per_iteration
    blend = (exp.online.real_days - exp.planning_model_config().data_days) // t
    return sum(schedule.planning_days(i, t) for i in range(1, blend + 1))


def steady_start(exp: Experiment) -> int:
    """Real days after which every iteration learns: the replay's warm-up and a planning model's data."""
    data = exp.planning_model_config().data_days if getattr(exp, "planning", None) is not None else 0
    return max(exp.online.learning_starts_days, data)


def trial_time(exp: Experiment, rows: list[dict]) -> tuple[float, dict]:
    """A trial of `exp`'s predicted training time from a shorter trial's rows: the measured time up
    to its steady start, then seconds per real day and per planning day fitted (least squares)
    on its steady rows, times the days the full trial adds."""
    from rllib_office.control.tables import PLANNING_DAYS, REAL_DAYS

    real = np.array([r[REAL_DAYS] for r in rows], float)
    plan = np.array([r.get(PLANNING_DAYS, 0) for r in rows], float)
    secs = np.array([r["time_total_s"] for r in rows], float)
    steady = real > steady_start(exp)
    if steady.sum() < 3:
        raise ConfigError(f"bench sweep: a {exp.name!r} trial has too few rows past day {steady_start(exp)}")
    first = int(np.argmax(steady))
    # The learner is the bottleneck: one update per day trained on, real or planning (updates_per_day).
    trained = (real + plan)[steady] - (real + plan)[first]
    per_day = float(np.linalg.lstsq(trained[:, None], secs[steady] - secs[first], rcond=None)[0][0])
    add_real = exp.online.real_days - real[first]
    add_plan = planning_days(exp) - plan[first]
    total = float(secs[first] + per_day * (add_real + add_plan))
    fit = {
        "measured_days": int(real[-1]),
        "measured_s": float(secs[-1]),
        "s_per_1000_days_trained": 1000 * per_day,
        "planning_days": planning_days(exp),
        "predicted_s": total,
    }
    return total, fit


def extrapolate(full: ResolvedSweep, fraction_dir: Path, pretrain_s: float = 0.0) -> dict:
    """The full sweep's predicted wall time (s), and what it is made of."""
    fits: dict[str, list[dict]] = {}
    for name, rows in _trials(fraction_dir):
        if name in full.experiments:
            fits.setdefault(name, []).append(trial_time(Experiment.model_validate(full.experiments[name]), rows)[1])
    missing = sorted(set(full.experiments) - set(fits))
    if missing:
        raise ConfigError(f"bench sweep: {fraction_dir} has no trial of {missing[0]!r}")
    per_trial = {n: float(np.mean([f["predicted_s"] for f in fs])) for n, fs in fits.items()}
    seeds = full.trials // len(full.experiments)
    factor = overhead_factor(fraction_dir, full.sweep.max_concurrent_trials)
    wall = factor * sum(per_trial.values()) * seeds / full.sweep.max_concurrent_trials + pretrain_s
    return {
        "sweep": full.sweep.name,
        "trials": full.trials,
        "concurrency": full.sweep.max_concurrent_trials,
        "per_trial_s": per_trial,
        "fits": {n: fs[0] for n, fs in fits.items()},
        "overhead_factor": factor,
        "pretrain_s": pretrain_s,
        "wall_s": wall,
    }
