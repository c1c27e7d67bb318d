"""The planning model: an MLP from a day's 10 points to the mean worker's demand in each hour.

Inputs and outputs are standardized with the training days' statistics (kept as buffers, so a
saved model carries them): without it the points (0 to 10) and the demand (about 15 to 160 Wh)
would be fit on very different scales and the small hours would barely count. Predictions are
clipped hour by hour to the demand range of the training days, so the model never extrapolates
past what it has seen (`PlanningEnv` also refuses a predicted bill <= 0, where the log reward
is undefined).

Saved as a folder: `model.pt` (the state_dict, statistics included) and `metadata.json` (the
config it was built from, its training report, the code version); `load_planning_model` rebuilds it.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import numpy as np
import torch
from torch import nn

from rllib_office.errors import ConfigError
from rllib_office.planning.config import PlanningModelConfig
from rllib_office.planning.prediction import STATS, day_inputs, input_size
from rllib_office.sim.scenario import HOURS

WEIGHTS_FILE, METADATA_FILE = "model.pt", "metadata.json"
_ACTIVATIONS = {"relu": nn.ReLU, "tanh": nn.Tanh, "elu": nn.ELU, "silu": nn.SiLU}


def model_inputs(points: torch.Tensor, inputs: str) -> torch.Tensor:
    """The network's inputs of points (N, 10) as a tensor: `prediction.day_inputs` (the points,
    their ranks within the day, or both), the one rule the numpy path reads too."""
    return torch.from_numpy(day_inputs(points.detach().cpu().numpy(), inputs))


def _std(x: np.ndarray) -> np.ndarray:
    """Per-column sd, 1 where a column is constant (it is then only centred)."""
    s = x.std(axis=0)
    return np.where(s > 1e-8, s, 1.0)


class PlanningModel(nn.Module):
    """points (N, 10) -> demand_wh (N, 10): `layers` hidden layers of `hidden` units."""

    def __init__(self, config: PlanningModelConfig) -> None:
        super().__init__()
        self.config = config
        sizes = [input_size(config.inputs)] + [config.hidden] * config.layers
        layers: list[nn.Module] = []
        for a, b in zip(sizes[:-1], sizes[1:], strict=True):
            layers += [nn.Linear(a, b), _ACTIVATIONS[config.activation]()]
        self.net = nn.Sequential(*layers, nn.Linear(sizes[-1], HOURS))
        for name in STATS:  # identity until `set_statistics`; saved with the weights
            size = sizes[0] if name.startswith("x_") else HOURS
            self.register_buffer(name, torch.ones(size) if name.endswith(("std", "max")) else torch.zeros(size))
        self.report: dict[str, Any] = {}

    def set_statistics(self, points: np.ndarray, demand_wh: np.ndarray) -> None:
        """Standardization (of the network's inputs) and clipping range from the training days."""
        x = day_inputs(np.asarray(points, np.float64), self.config.inputs)
        stats = {
            "x_mean": x.mean(0),
            "x_std": _std(x),
            "y_mean": demand_wh.mean(0),
            "y_std": _std(demand_wh),
            "y_min": demand_wh.min(0),
            "y_max": demand_wh.max(0),
        }
        for name, value in stats.items():
            getattr(self, name).copy_(torch.as_tensor(value, dtype=torch.float32))

    def inputs(self, points: torch.Tensor) -> torch.Tensor:
        """The network's inputs of the points (`model_inputs` of the config's `inputs`)."""
        return model_inputs(points, self.config.inputs)

    def normalized(self, points: torch.Tensor) -> torch.Tensor:
        """The network's output: standardized demand (the training loss is taken here)."""
        return self.net((self.inputs(points) - self.x_mean) / self.x_std)

    def target(self, demand_wh: torch.Tensor) -> torch.Tensor:
        return (demand_wh - self.y_mean) / self.y_std

    def forward(self, points: torch.Tensor) -> torch.Tensor:
        """Demand in Wh, clipped to the range of the training days."""
        y = self.normalized(points) * self.y_std + self.y_mean
        return torch.clamp(y, self.y_min, self.y_max)

    def predict(self, points: np.ndarray) -> np.ndarray:
        """Demand (N, 10) in Wh, float64, for points (N, 10)."""
        with torch.no_grad():
            x = torch.as_tensor(np.atleast_2d(points), dtype=torch.float32)
            return self(x).numpy().astype(np.float64)

    # -- files -------------------------------------------------------------------------------
    def save(self, folder: str | Path) -> Path:
        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        torch.save(self.state_dict(), folder / WEIGHTS_FILE)
        from rllib_office.version import __version__

        meta = {"config": self.config.model_dump(mode="json"), "report": self.report, "code_version": __version__}
        (folder / METADATA_FILE).write_text(json.dumps(meta, indent=2))
        return folder

    def get_state(self) -> dict[str, Any]:
        """Picklable state (the algorithm checkpoints it): config, weights (numpy arrays, so the
        state loads without torch: `prediction.StackedMembers` predicts from it), report."""
        weights = {k: v.detach().cpu().numpy().copy() for k, v in self.state_dict().items()}
        return {"config": self.config.model_dump(mode="json"), "weights": weights, "report": dict(self.report)}

    @classmethod
    def from_state(cls, state: dict[str, Any]) -> PlanningModel:
        model = cls(PlanningModelConfig.model_validate(state["config"]))
        model.load_state_dict({k: torch.as_tensor(v) for k, v in state["weights"].items()})
        model.report = dict(state["report"])
        return model.eval()


def load_planning_model(folder: str | Path) -> PlanningModel:
    """A saved planning model (`PlanningModel.save`), ready to predict."""
    folder = Path(folder)
    if not (folder / METADATA_FILE).exists():
        raise ConfigError(f"planning model: {str(folder)!r} holds no {METADATA_FILE}; train one first")
    meta = json.loads((folder / METADATA_FILE).read_text())
    weights = torch.load(folder / WEIGHTS_FILE, weights_only=True)
    return PlanningModel.from_state({"config": meta["config"], "weights": weights, "report": meta["report"]})
