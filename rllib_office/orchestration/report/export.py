"""Keep a finished sweep's tables (no checkpoints) where the docs can cite them.

`rllib-office export SWEEP_DIR docs/results/NAME` copies what `rllib-office report` reads (the
sweep's `sweep.json` and `trials.json`; each finished trial's `trial.json`, `experiment.json`,
`summary.json`, `days.parquet` and `evals.parquet`) and nothing else: a few hundred kB a trial
instead of hundreds of MB of checkpoints, so the runs behind a table can live in the repository
and `rllib-office report docs/results/NAME` regenerates the table and its figures exactly.

`--add` puts a later sweep's trials beside those already kept (the seeds a session could not
fit, run in another): the same sweep name, no (controller, seed) twice. The kept sweep.json
stays the first export's; each added sweep's is kept in `added_sweeps.json`, and trials.json
lists every trial.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

from rllib_office.errors import ConfigError

SWEEP_FILES = ("sweep.json", "trials.json")
TRIAL_FILES = ("trial.json", "experiment.json", "summary.json", "days.parquet", "evals.parquet")
ADDED_FILE = "added_sweeps.json"  # the sweep.json of each sweep `--add` put beside the first


def _sweep_name(folder: Path) -> str:
    return json.loads((folder / SWEEP_FILES[0]).read_text())["resolved"]["sweep"]["name"]


def _finished_trials(sweep_dir: Path) -> list[Path]:
    """The finished trial folders of a sweep folder (one line if it is none, or has none yet)."""
    if not (sweep_dir / SWEEP_FILES[0]).exists():
        raise ConfigError(f"export: {str(sweep_dir)!r} is not a sweep folder (no {SWEEP_FILES[0]})")
    trials = sorted(p.parent for p in sweep_dir.glob(f"*/{TRIAL_FILES[0]}"))
    if not trials:
        raise ConfigError(f"export: {str(sweep_dir)!r} has no finished trial yet")
    return trials


def _group_seeds(trials: list[Path]) -> set[tuple[str, int]]:
    """(controller label, seed) of each trial folder: what must not be kept twice."""
    out = set()
    for t in trials:
        info = json.loads((t / TRIAL_FILES[0]).read_text())
        out.add((info["group"], int(info["seed"])))
    return out


def add_tables(sweep_dir: Path, dest: Path) -> list[Path]:
    """Copy `sweep_dir`'s finished trials into the kept sweep `dest` (see the module docstring)."""
    sweep_dir = sweep_dir.resolve()
    if not (dest / SWEEP_FILES[0]).exists():
        raise ConfigError(f"export --add: {str(dest)!r} keeps no sweep yet; export the first one without --add")
    new = _finished_trials(sweep_dir)
    name, kept_name = _sweep_name(sweep_dir), _sweep_name(dest)
    if name != kept_name:
        raise ConfigError(
            f"export --add: {str(sweep_dir)!r} is sweep {name!r}, {str(dest)!r} keeps "
            f"{kept_name!r}: only trials of the same sweep are kept together"
        )
    kept = sorted(p.parent for p in dest.glob(f"*/{TRIAL_FILES[0]}"))
    twice = sorted(_group_seeds(new) & _group_seeds(kept))
    if twice:
        label, seed = twice[0]
        raise ConfigError(f"export --add: {str(dest)!r} already keeps {label!r} seed {seed} ({len(twice)} such)")
    written = [_copy_trial(t, dest) for t in new]
    index = json.loads((dest / SWEEP_FILES[1]).read_text()) + json.loads((sweep_dir / SWEEP_FILES[1]).read_text())
    (dest / SWEEP_FILES[1]).write_text(json.dumps(index, indent=2))
    added = json.loads((dest / ADDED_FILE).read_text()) if (dest / ADDED_FILE).exists() else []
    added.append(json.loads((sweep_dir / SWEEP_FILES[0]).read_text()))
    (dest / ADDED_FILE).write_text(json.dumps(added, indent=2))
    return written


def _copy_trial(trial: Path, dest: Path) -> Path:
    out = dest / trial.name
    out.mkdir(exist_ok=True)
    for name in TRIAL_FILES:
        shutil.copyfile(trial / name, out / name)
    return out


def export_tables(sweep_dir: Path, dest: Path) -> list[Path]:
    """Copy the report's inputs from `sweep_dir` into `dest`; returns the trial folders written."""
    sweep_dir = sweep_dir.resolve()
    trials = _finished_trials(sweep_dir)
    dest.mkdir(parents=True, exist_ok=True)
    for name in SWEEP_FILES:
        if (sweep_dir / name).exists():
            shutil.copyfile(sweep_dir / name, dest / name)
    return [_copy_trial(t, dest) for t in trials]
