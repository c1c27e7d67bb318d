"""The loggers of a run's trials: Tune's result.json and progress.csv always, TensorBoard's event
files only when asked.

Tune adds a CSV, a JSON and a TensorBoard logger to every run unless one of that kind is passed;
result.json and progress.csv are what the suite reads (`tune_files`), so those stay Tune's. Its
TensorBoard logger turns every scalar of every result into a protobuf event in the driver while
the trial waits for its next call: `train online_sac --set online.real_days=3000` took 54-61 s
of wall time with it and 47-48 s without (a sweep's A/B was within noise: docs/speed.md).
A run started before the suite chose its loggers keeps Tune's three when it resumes: Tune
stores them with the run.
"""

from __future__ import annotations

from typing import Any

from ray.tune.logger import TBXLoggerCallback


class NoTensorBoard(TBXLoggerCallback):
    """Takes the TensorBoard logger's place, so Tune adds none, and writes nothing."""

    def log_trial_start(self, trial: Any) -> None:
        pass

    def log_trial_result(self, iteration: int, trial: Any, result: dict) -> None:
        pass

    def log_trial_end(self, trial: Any, failed: bool = False) -> None:
        pass


def tune_loggers(tensorboard: bool = False) -> list[TBXLoggerCallback]:
    """For a RunConfig's callbacks: Tune's TensorBoard logger, or the one that writes nothing."""
    return [TBXLoggerCallback() if tensorboard else NoTensorBoard()]
