"""The planning model's hyperparameters, from `tune_configs/planning/NAME.yaml`, validated once."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Literal

from pydantic import Field, model_validator

from rllib_office.config_files import ConfigModel, config_path, deep_merge, read_config
from rllib_office.errors import validated
from rllib_office.paths import PLANNING_CONFIG_DIR


class PlanningModelConfig(ConfigModel):
    """What the planning model is fit on, its network and its optimizer (docs/method.md)."""

    scenario: str
    scenario_overrides: dict[str, Any] = Field(default_factory=dict)
    seed: int = Field(ge=0)
    data_days: int = Field(ge=2, description="real days it is fit on; the held-out days are among them")
    heldout_days: int = Field(ge=1)
    hidden: int = Field(ge=1)
    layers: int = Field(ge=1)
    activation: Literal["relu", "tanh", "elu", "silu"]
    # What the network reads of a day's points (planning/model.py, `model_inputs`): the points;
    # their ranks within the day (the order the 2021 workers respond to, docs/simulator.md); or
    # both side by side. The default is for models saved before the field existed (all points).
    inputs: Literal["points", "ranks", "points_and_ranks"] = Field(
        default="points", description="the network's inputs: points | ranks | points_and_ranks"
    )
    lr: float = Field(gt=0, allow_inf_nan=False)
    weight_decay: float = Field(ge=0, allow_inf_nan=False)
    max_epochs: int = Field(ge=1)
    batch_size: int = Field(ge=1)
    patience_epochs: int = Field(ge=1)
    test_days: int = Field(ge=1, description="fresh simulator days its error is reported on")
    torch_threads: int = Field(ge=1, description="threads while fitting (restored after)")

    @model_validator(mode="after")
    def _split_leaves_training_days(self) -> PlanningModelConfig:
        if self.heldout_days >= self.data_days:
            raise ValueError(f"heldout_days ({self.heldout_days}) must be below data_days ({self.data_days})")
        return self

    @property
    def fit_days(self) -> int:
        """Days the weights are fit on (data_days less the held-out ones)."""
        return self.data_days - self.heldout_days


def load_planning_config(name: str | Path, overrides: dict[str, Any] | None = None) -> PlanningModelConfig:
    """A validated config from a name or path (with `extends:`) and overrides; one-line errors."""
    path = config_path(name, PLANNING_CONFIG_DIR, "planning model")
    data = deep_merge(read_config(path), overrides or {})
    return validated(PlanningModelConfig, data, f"planning model {path.stem!r}")
