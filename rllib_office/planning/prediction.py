"""Prediction without torch: what a planning model reads of a day, its members' forward pass in
numpy, and what a prediction is worth.

Torch is needed to fit a member (planning/fit.py), not to use one: a planner scores thousands of
small candidate days a day, and an evening of the advisor that refits nothing should not pay
torch's import (over a second on one core). So the members' weights are kept as numpy arrays
(`PlanningModel.get_state`), and `StackedMembers` runs `PlanningModel.forward` for all members
at once, in float64: standardize, the MLP, unstandardize, clip to the training days' range.
`day_inputs` is the one home of the network's inputs (the torch model calls it too), so the two
paths read a day the same way.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from rllib_office.planning.config import PlanningModelConfig
from rllib_office.sim.office import Office
from rllib_office.sim.scenario import HOURS, load_scenario

STATS = ("x_mean", "x_std", "y_mean", "y_std", "y_min", "y_max")  # PlanningModel's buffers
ACTIVATIONS: dict[str, Callable[[np.ndarray], np.ndarray]] = {
    "relu": lambda x: np.maximum(x, 0.0),
    "tanh": np.tanh,
    "elu": lambda x: np.where(x > 0, x, np.expm1(np.minimum(x, 0.0))),
    "silu": lambda x: x / (1.0 + np.exp(-x)),
}


def day_inputs(points: np.ndarray, inputs: str) -> np.ndarray:
    """The network's inputs of points (N, 10), in their dtype: the points, their ranks within the
    day (0 for the lowest, ties to the earlier hour, as the 2021 workers break them; scaled to
    [0, 1]), or both. The ranks change only where two hours' points cross, so a model of them is
    piecewise constant in the points: the office's bill moves in the same steps (docs/method.md)."""
    if inputs == "points":
        return points
    order = np.argsort(points.astype(np.float32), axis=1, kind="stable")  # float32 in every path: one order of ties
    ranks = np.argsort(order, axis=1, kind="stable").astype(points.dtype) / (HOURS - 1)
    return ranks if inputs == "ranks" else np.concatenate([points, ranks], axis=1)


def input_size(inputs: str) -> int:
    return 2 * HOURS if inputs == "points_and_ranks" else HOURS


@dataclass(frozen=True)
class StackedMembers:
    """K members' layers stacked (weights (K, out, in), biases (K, out)) and their statistics
    (K, 1, size), float64: the planner's predictions as a few batched matmuls."""

    layers: list[tuple[np.ndarray, np.ndarray]]
    stats: dict[str, np.ndarray]
    activation: str
    inputs: str

    @classmethod
    def from_states(cls, states: Sequence[Mapping[str, Any]], config: PlanningModelConfig) -> StackedMembers:
        """From the members' states (`PlanningModel.get_state`: numpy weights keyed as the
        state_dict, `net.<i>.weight` for the i-th module of the network)."""
        weights = [s["weights"] for s in states]

        def stack(key: str) -> np.ndarray:
            return np.stack([np.asarray(w[key]).astype(np.float64) for w in weights])

        linears = sorted(int(k.split(".")[1]) for k in weights[0] if k.startswith("net.") and k.endswith(".weight"))
        layers = [(stack(f"net.{i}.weight"), stack(f"net.{i}.bias")) for i in linears]
        stats = {name: stack(name)[:, None, :] for name in STATS}
        return cls(layers, stats, config.activation, config.inputs)

    def predict_all(self, points: np.ndarray) -> np.ndarray:
        """Each member's demand (K, N, 10) in Wh for points (N, 10)."""
        st, act = self.stats, ACTIVATIONS[self.activation]
        x = day_inputs(np.atleast_2d(np.asarray(points, np.float64)), self.inputs)
        h = (x[None] - st["x_mean"]) / st["x_std"]
        for j, (w, b) in enumerate(self.layers):
            h = h @ w.transpose(0, 2, 1) + b[:, None, :]
            if j < len(self.layers) - 1:
                h = act(h)
        return np.clip(h * st["y_std"] + st["y_mean"], st["y_min"], st["y_max"])


def member_bills(office: Office, members: StackedMembers, actions: np.ndarray, tariff: np.ndarray) -> np.ndarray:
    """Each member's predicted bill (K, N) of actions (N, 10) under the day's tariff: the
    office's bill (`Office.outcome`) of each member's demand for the actions' points."""
    points = office.points_from_action(np.atleast_2d(actions))
    demand = members.predict_all(points)  # (K, N, 10)
    k, n = demand.shape[:2]
    cost = office.outcome(np.repeat(points[None], k, 0).reshape(k * n, HOURS), demand.reshape(k * n, HOURS), tariff)
    return cost.cost_usd.reshape(k, n)


def office_of(config: PlanningModelConfig) -> Office:
    """The office a planning model is fit for (its bills are how its errors are priced)."""
    return Office(load_scenario(config.scenario, **config.scenario_overrides))


def prediction_errors(
    predict_wh: np.ndarray, office: Office, points: np.ndarray, demand: np.ndarray, tariff: np.ndarray | None = None
) -> dict:
    """Mean absolute error per hour (Wh), RMSE (Wh) and mean absolute error of the day's $;
    `tariff`: each day's (N, 10), in an office whose tariff changes by day."""
    err = predict_wh - demand
    usd = office.outcome(points, predict_wh, tariff).cost_usd - office.outcome(points, demand, tariff).cost_usd
    return {
        "mae_wh": float(np.abs(err).mean()),
        "rmse_wh": float(np.sqrt((err**2).mean())),
        "usd_per_day_mae": float(np.abs(usd).mean()),
    }
