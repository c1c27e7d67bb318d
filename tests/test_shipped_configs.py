"""Every experiment and sweep the repository ships validates before Ray starts: a field renamed in
a schema, or a sweep naming an experiment that is gone, fails here and not in a user's first run.
The bases other experiments extend (no `name` of their own) are checked through those that do."""

from __future__ import annotations

from pathlib import Path

import pytest
import yaml

from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.orchestration.config.sweep import load_sweep

CONFIGS = Path(__file__).resolve().parents[1] / "tune_configs"
EXPERIMENTS = [p for p in sorted((CONFIGS / "experiments").glob("*.yaml")) if "name" in yaml.safe_load(p.read_text())]
SWEEPS = sorted((CONFIGS / "sweeps").glob("*.yaml"))


@pytest.mark.parametrize("path", EXPERIMENTS, ids=lambda p: p.stem)
def test_every_shipped_experiment_validates(path):
    assert load_experiment(path).name == yaml.safe_load(path.read_text())["name"]


@pytest.mark.parametrize("path", SWEEPS, ids=lambda p: p.stem)
def test_every_shipped_sweep_validates_with_each_of_its_trials(path):
    assert load_sweep(path).trials >= 1
