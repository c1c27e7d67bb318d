"""The planning model's data and training, and its error in the units that matter (Wh and $).

Data: days of the target office under uniformly random actions (every point level and ordering
the policy could ask for), or the run's own real days (2-Stage DAgger). `data_days` days in all;
`heldout_days` of them, drawn at random, are held out to pick the epoch with the lowest held-out
loss, so the data cost is `data_days` as in the paper. The error is reported on those held-out
days and on `test_days` fresh simulator days (an evaluation with full simulator access, never
training data), each beside the constant baseline that predicts the training days' mean demand.
"""

from __future__ import annotations

import copy
import time
from typing import Any

import numpy as np
import torch

from rllib_office.planning.config import PlanningModelConfig
from rllib_office.planning.model import PlanningModel
from rllib_office.planning.prediction import office_of, prediction_errors
from rllib_office.sim.office import Office
from rllib_office.sim.scenario import HOURS

# Streams of the config's seed: the data days' draw, the split and torch, the test days.
_DATA_STREAM, _FIT_STREAM, _TEST_STREAM = 0, 1, 2


def random_days(office: Office, n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """n days of uniformly random actions: their points (n, 10) and mean demand (n, 10) in Wh."""
    points = office.points_from_action(rng.uniform(-1.0, 1.0, size=(n, HOURS)))
    return points, office.mean_demand(points)  # demand needs no tariff (a real-time-price office has none fixed)


def data_days(config: PlanningModelConfig, office: Office) -> tuple[np.ndarray, np.ndarray]:
    """The config's `data_days` random days of the target office (seeded)."""
    return random_days(office, config.data_days, np.random.default_rng([config.seed, _DATA_STREAM]))


def _errors(model: PlanningModel, office: Office, points: np.ndarray, demand: np.ndarray) -> dict[str, Any]:
    constant = np.broadcast_to(model.y_mean.numpy().astype(np.float64), demand.shape)
    return {
        "days": len(points),
        "model": prediction_errors(model.predict(points), office, points, demand),
        "constant": prediction_errors(constant, office, points, demand),
    }


def fit_planning_model(
    config: PlanningModelConfig, points: np.ndarray, demand: np.ndarray, office: Office | None = None
) -> PlanningModel:
    """Fit on `points -> demand` days (held-out split inside); the model's `report` says how well."""
    if len(points) != config.data_days:
        raise ValueError(f"expected {config.data_days} data days (got {len(points)})")
    office = office or office_of(config)
    start = time.perf_counter()
    rng = np.random.default_rng([config.seed, _FIT_STREAM])
    order = rng.permutation(len(points))
    held, fit = order[: config.heldout_days], order[config.heldout_days :]
    tensors = [torch.as_tensor(a, dtype=torch.float32) for a in (points[fit], demand[fit], points[held], demand[held])]
    threads = torch.get_num_threads()
    with torch.random.fork_rng():  # seeded init and shuffles without touching the caller's RNG
        torch.manual_seed(int(rng.integers(2**31)))
        torch.set_num_threads(config.torch_threads)
        try:
            model = PlanningModel(config)
            model.set_statistics(points[fit], demand[fit])
            best_epoch, epochs, best_loss = _train(model, config, *tensors)
        finally:
            torch.set_num_threads(threads)
    model.eval()
    test_points, test_demand = random_days(office, config.test_days, np.random.default_rng([config.seed, _TEST_STREAM]))
    model.report = {
        "fit_days": len(fit),
        "heldout_days": len(held),
        "best_epoch": best_epoch,
        "epochs_run": epochs,
        "heldout_loss": best_loss,
        "fit_seconds": time.perf_counter() - start,
        "heldout": _errors(model, office, points[held], demand[held]),
        "test": _errors(model, office, test_points, test_demand),
    }
    return model


def _train(
    model: PlanningModel,
    config: PlanningModelConfig,
    x: torch.Tensor,
    y: torch.Tensor,
    x_held: torch.Tensor,
    y_held: torch.Tensor,
) -> tuple[int, int, float]:
    """Adam with L2 weight decay on standardized MSE; keeps the epoch with the lowest held-out
    loss and stops after `patience_epochs` without improvement. Returns (best, run, best loss)."""
    opt = torch.optim.Adam(model.net.parameters(), lr=config.lr, weight_decay=config.weight_decay)
    target, target_held = model.target(y), model.target(y_held)
    best_loss, best_epoch, best_state = float("inf"), 0, copy.deepcopy(model.state_dict())
    epoch = 0
    for epoch in range(1, config.max_epochs + 1):
        model.train()
        for idx in torch.randperm(len(x)).split(config.batch_size):
            loss = torch.nn.functional.mse_loss(model.normalized(x[idx]), target[idx])
            opt.zero_grad(set_to_none=True)
            loss.backward()
            opt.step()
        with torch.no_grad():
            held = float(torch.nn.functional.mse_loss(model.normalized(x_held), target_held))
        if held < best_loss:
            best_loss, best_epoch, best_state = held, epoch, copy.deepcopy(model.state_dict())
        elif epoch - best_epoch >= config.patience_epochs:
            break
    model.load_state_dict(best_state)
    return best_epoch, epoch, best_loss


def train_planning_model(config: PlanningModelConfig) -> PlanningModel:
    """A planning model fit on the config's random days of its target office."""
    office = office_of(config)
    return fit_planning_model(config, *data_days(config, office), office=office)


def report_text(report: dict[str, Any]) -> str:
    """The report as a few lines: the error on held-out and fresh days beside the constant baseline."""
    lines = [
        f"fit on {report['fit_days']} days, best epoch {report['best_epoch']} of {report['epochs_run']} "
        f"(held-out loss {report['heldout_loss']:.4f}), {report['fit_seconds']:.1f} s",
        f"{'':<26}{'MAE Wh/hour':>12}{'RMSE Wh':>10}{'MAE $/day':>11}",
    ]
    for part in ("heldout", "test"):
        for who in ("model", "constant"):
            e = report[part][who]
            name = f"{part} ({report[part]['days']} d) {who}"
            lines.append(f"{name:<26}{e['mae_wh']:>12.2f}{e['rmse_wh']:>10.2f}{e['usd_per_day_mae']:>11.2f}")
    return "\n".join(lines)
