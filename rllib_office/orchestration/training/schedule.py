"""When a run stops, what its progress bar counts, how often it checkpoints, how many
checkpoints it keeps: read by the driver (`train`, `sweep`) and by the trial that runs it.
"""

from __future__ import annotations

from typing import NamedTuple

from rllib_office.orchestration.config.experiment import Experiment
from rllib_office.orchestration.training.resolve import ResolvedExperiment


def checkpoints_to_keep(exp: Experiment) -> int | None:
    """Online runs keep their latest few checkpoints; a pretraining keeps every one (the
    pretraining ablation fine-tunes several of them)."""
    return exp.online.checkpoints_to_keep if exp.online is not None else None


class Schedule(NamedTuple):
    """When a run stops, what its progress bar counts, how often it checkpoints (iterations)."""

    key: str
    stop_at: int
    progress_key: str
    total: int
    unit: str
    checkpoint_every: int


def schedule(run: ResolvedExperiment) -> Schedule:
    """Online (black-box, model-predictive) runs stop at their real days; pretraining after its epochs' iterations."""
    from rllib_office.control.tables import REAL_DAYS, SIMULATED_DAYS

    exp = run.experiment
    o = exp.day_run
    if o is not None:
        return Schedule(REAL_DAYS, o.real_days, REAL_DAYS, o.real_days, "day", o.checkpoint_every_iterations)
    p, rows = exp.pretrain, run.dataset_rows
    iterations = p.iterations(exp.sac.batch_size, rows)
    total = iterations * p.updates_per_iteration * exp.sac.batch_size
    per_epoch = rows / (p.updates_per_iteration * exp.sac.batch_size)
    every = max(1, round(p.checkpoint_every_epochs * per_epoch))
    return Schedule("training_iteration", iterations, SIMULATED_DAYS, total, "row", every)
