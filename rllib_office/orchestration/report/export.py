"""Keep a finished sweep's tables (no checkpoints) where the docs can cite them.

`rllib-office export SWEEP_DIR docs/results/NAME` copies what `rllib-office report` reads (the
sweep's `sweep.json` and `trials.json`; each finished trial's `trial.json`, `experiment.json`,
`summary.json`, `days.parquet` and `evals.parquet`) and nothing else: a few hundred kB a trial
instead of hundreds of MB of checkpoints, so the runs behind a table can live in the repository
and `rllib-office report docs/results/NAME` regenerates the table and its figures exactly.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from rllib_office.errors import ConfigError

SWEEP_FILES = ("sweep.json", "trials.json")
TRIAL_FILES = ("trial.json", "experiment.json", "summary.json", "days.parquet", "evals.parquet")


def export_tables(sweep_dir: Path, dest: Path) -> list[Path]:
    """Copy the report's inputs from `sweep_dir` into `dest`; returns the trial folders written."""
    sweep_dir = sweep_dir.resolve()
    if not (sweep_dir / SWEEP_FILES[0]).exists():
        raise ConfigError(f"export: {str(sweep_dir)!r} is not a sweep folder (no {SWEEP_FILES[0]})")
    trials = sorted(p.parent for p in sweep_dir.glob(f"*/{TRIAL_FILES[0]}"))
    if not trials:
        raise ConfigError(f"export: {str(sweep_dir)!r} has no finished trial yet")
    dest.mkdir(parents=True, exist_ok=True)
    for name in SWEEP_FILES:
        if (sweep_dir / name).exists():
            shutil.copyfile(sweep_dir / name, dest / name)
    written = []
    for trial in trials:
        out = dest / trial.name
        out.mkdir(exist_ok=True)
        for name in TRIAL_FILES:
            shutil.copyfile(trial / name, out / name)
        written.append(out)
    return written
