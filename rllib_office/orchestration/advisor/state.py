"""The advisor's state folder: what it needs to advise tomorrow, and nothing that can be half
written.

- `experiment.json`: the validated experiment (the office, the controller kind and its options,
  the seed), written once by `init_state`;
- `state.pkl`: the accepted days of the meter log (control.meter_log.MeterDays) and the
  controller's state after the last of them (`DayLoop.get_state`: the policy, its day table, the
  office's day state), in one file, so the two never disagree.
Every write goes to a temporary file in the folder, is flushed to disk, then `os.replace`s the
old file: a crash or Ctrl-C at any point leaves the previous state whole, and a refused log
writes nothing.
"""

from __future__ import annotations

import json
import os
import pickle
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from rllib_office.control.meter_log import MeterDays
from rllib_office.errors import ConfigError
from rllib_office.orchestration.config.experiment import Experiment

EXPERIMENT = "experiment.json"
STATE = "state.pkl"
FORMAT = 1  # of state.pkl


@dataclass
class AdvisorState:
    """The accepted days and the controller's state after them (None before the first day)."""

    days: MeterDays = field(default_factory=MeterDays.empty)
    loop: dict[str, Any] | None = None


def write_atomic(path: Path, data: bytes) -> None:
    """`data` as the file at `path`, whole or not at all (see the module doc)."""
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        with tmp.open("wb") as f:
            f.write(data)
            f.flush()
            os.fsync(f.fileno())
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)
    fd = os.open(path.parent, os.O_RDONLY)
    try:
        os.fsync(fd)  # the rename itself reaches the disk
    finally:
        os.close(fd)


def init_state(folder: str | Path, exp: Experiment) -> Path:
    """A new state folder for the experiment's controller; one that holds a state is refused
    (never overwritten: its accepted days would be lost)."""
    folder = Path(folder)
    if (folder / EXPERIMENT).exists() or (folder / STATE).exists():
        raise ConfigError(f"{folder}: already an advisor state folder; choose another (its days are kept)")
    folder.mkdir(parents=True, exist_ok=True)
    write_atomic(folder / EXPERIMENT, json.dumps(exp.model_dump(mode="json"), indent=2).encode())
    save_state(folder, AdvisorState())
    return folder


def load_experiment_of(folder: str | Path) -> Experiment:
    from rllib_office.errors import validated

    path = Path(folder) / EXPERIMENT
    if not path.is_file():
        raise ConfigError(f"{folder}: not an advisor state folder (no {EXPERIMENT}; make one with `advise-init`)")
    return validated(Experiment, json.loads(path.read_text()), str(path))


def load_state(folder: str | Path) -> AdvisorState:
    path = Path(folder) / STATE
    if not path.is_file():
        raise ConfigError(f"{folder}: not an advisor state folder (no {STATE}; make one with `advise-init`)")
    with path.open("rb") as f:
        data = pickle.load(f)
    if data.get("format") != FORMAT:
        raise ConfigError(f"{path}: state format {data.get('format')!r}; this advisor reads format {FORMAT}")
    return AdvisorState(data["days"], data["loop"])


def save_state(folder: str | Path, state: AdvisorState) -> None:
    payload = {"format": FORMAT, "days": state.days, "loop": state.loop}
    write_atomic(Path(folder) / STATE, pickle.dumps(payload, protocol=pickle.HIGHEST_PROTOCOL))
