"""The learner's fast paths change no bit of training.

With one-day episodes every transition is terminated, so SAC's Bellman target is the reward
alone; `SACMLPTorchRLModule` then skips the target networks' (and the next state's policy)
forward passes, `OfficeSACTorchLearner.compute_gradients` takes one backward pass of the summed
losses, its `apply_gradients` checks all gradients at once, and RLlib's loss logs its stats once
per update. Two learners from the same seed, one with the fast paths and one with RLlib's
(targets run, a backward pass per optimizer, its own `apply_gradients`, stats per minibatch),
must produce the same logged stats, the same parameters and the same random stream, update
after update.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch
from ray.rllib.algorithms.sac.torch.sac_torch_learner import SACTorchLearner
from ray.rllib.core import DEFAULT_MODULE_ID
from ray.rllib.core.columns import Columns

from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.orchestration.training.algo_config import algorithm_config
from rllib_office.paths import CONFIG_DIR
from rllib_office.rl.learner import OfficeSACTorchLearner
from rllib_office.rl.module import SACMLPTorchRLModule
from rllib_office.rl.replay import learner_batch
from rllib_office.sim.env import OfficeEnv

FORWARD_TARGET = SACMLPTorchRLModule.forward_target  # unwrapped, whatever a test patches
LOSSES = ("policy_loss", "qf_loss", "alpha_loss", "qf_mean", "td_error_mean")


def _columns(rng: np.random.Generator, n: int, terminated: np.ndarray) -> dict[str, np.ndarray]:
    return {
        Columns.OBS: rng.random((n, 10), np.float32),
        Columns.ACTIONS: rng.uniform(-1, 1, (n, 10)).astype(np.float32),
        Columns.REWARDS: rng.normal(-5, 0.3, n).astype(np.float32),
        Columns.NEXT_OBS: rng.random((n, 10), np.float32),
        Columns.TERMINATEDS: terminated,
    }


def _learner(monkeypatch, fast: bool):
    """A fresh learner of the online experiment (batch 64), seeded; `fast` False: RLlib's paths."""
    monkeypatch.setattr(SACMLPTorchRLModule, "skip_terminal_targets", fast)
    monkeypatch.setattr(OfficeSACTorchLearner, "single_backward", fast)
    monkeypatch.setattr(OfficeSACTorchLearner, "latest_loss_stats", fast)
    step = OfficeSACTorchLearner.__dict__["apply_gradients"] if fast else SACTorchLearner.apply_gradients
    monkeypatch.setattr(OfficeSACTorchLearner, "apply_gradients", step)
    exp = load_experiment(CONFIG_DIR / "experiments" / "online_sac.yaml", {"sac": {"batch_size": 64}})
    env = OfficeEnv(scenario=exp.scenario)
    torch.manual_seed(0)
    spaces = {DEFAULT_MODULE_ID: (env.observation_space, env.action_space)}
    return algorithm_config(exp).build_learner(spaces=spaces)


def _train(fast: bool, terminated: np.ndarray, monkeypatch) -> tuple[list[dict], dict, torch.Tensor, list[int]]:
    """Logged stats of 2 updates of 2 minibatches each, the final weights, the generator's state and
    the rows each target-network pass saw."""
    rows: list[int] = []

    def counted(self, batch, **kwargs):
        rows.append(len(batch[Columns.OBS]))
        return FORWARD_TARGET(self, batch, **kwargs)

    monkeypatch.setattr(SACMLPTorchRLModule, "forward_target", counted)
    learner = _learner(monkeypatch, fast)
    rng = np.random.default_rng(1)
    losses = []
    for _ in range(2):
        batch = learner_batch(_columns(rng, 128, terminated))
        out = learner.update(batch=batch, minibatch_size=64, num_epochs=1, shuffle_batch_per_epoch=False)
        stats = {k: v.peek() for k, v in out[DEFAULT_MODULE_ID].items()}
        assert set(LOSSES) <= set(stats)
        losses.append({k: float(v) for k, v in stats.items()})  # every logged stat
    weights = {k: v.detach().clone() for k, v in learner.module[DEFAULT_MODULE_ID].state_dict().items()}
    return losses, weights, torch.random.get_rng_state(), rows


@pytest.mark.parametrize("all_terminated", [True, False])
def test_fast_paths_change_no_bit(all_terminated, monkeypatch):
    terminated = np.ones(128, np.bool_)
    if not all_terminated:  # one transition that bootstraps: the targets must run (and matter)
        terminated[5] = False
    with_skip = _train(True, terminated, monkeypatch)
    without = _train(False, terminated, monkeypatch)
    assert with_skip[0] == without[0]  # every loss and stat, exactly
    assert with_skip[0][0] != with_skip[0][1]  # the updates did change something
    assert with_skip[1].keys() == without[1].keys()
    for name, value in with_skip[1].items():
        assert torch.equal(value, without[1][name]), name
    assert torch.equal(with_skip[2], without[2])  # the same random stream from here on
    assert without[3] == [64] * 4  # one target pass per minibatch, on its rows
    # No target pass at all in the minibatches where nothing bootstraps (row 5 is in each
    # update's first), RLlib's full pass in the others.
    assert with_skip[3] == ([] if all_terminated else [64, 64])


def test_a_non_finite_gradient_takes_rllibs_path(monkeypatch):
    """RLlib zeroes non-finite gradient values (with a warning) and steps: the fast path too."""
    weights = []
    for fast in (True, False):
        learner = _learner(monkeypatch, fast)
        grads = {pid: torch.full_like(p, 0.5) for pid, p in learner._params.items()}
        first = next(iter(grads))
        grads[first][0] = float("nan")
        learner.apply_gradients(grads)
        weights.append([p.detach().clone() for p in learner._params.values()])
    assert all(torch.equal(a, b) for a, b in zip(*weights, strict=True))
    assert all(torch.isfinite(w).all() for w in weights[0])
