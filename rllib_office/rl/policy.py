"""The learner's current policy, as the driver deploys it outside the env runners.

Three parts act with the policy in the driver itself: the screened deployment (its candidates
and its deterministic action, rllib_office.rl.screened_days), the planning rollouts (the
mixer's `sample`) and the evaluations (rllib_office.rl.books). They take the learner's own
RLModule, so they act with the newest weights (the env runners' copies lag one weight sync),
and they share this one object instead of each reaching into the learner group.

A trained policy deployed outside any Algorithm (the `screened_policy` kind: a checkpoint's or a
pretrained bundle's policy, advised to a building) is the same RLModule with those weights
(`trained_policy_module`, no Ray started) and the same deterministic action (`deterministic_actions`).
"""

from __future__ import annotations

from dataclasses import asdict
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch
from ray.rllib.core import DEFAULT_MODULE_ID
from ray.rllib.core.columns import Columns
from ray.rllib.core.rl_module.rl_module import RLModuleSpec

from rllib_office.rl.module import SACMLPTorchRLModule, network_config

POLICY_PARTS = ("pi_encoder.", "pi.")  # the policy network's parameters in a module's state (no critics)


class PolicyMismatch(ValueError):
    """A checkpoint's policy that does not load into the office's module (its caller names the field)."""


def deterministic_actions(module: SACMLPTorchRLModule, obs: np.ndarray) -> np.ndarray:
    """The module's deterministic actions for `obs` (one row per observation): its action
    distribution's `to_deterministic` (RLlib's squashed Gaussian gives its mean, unsquashed; the
    env runners clip it to the action box, as the office does)."""
    with torch.no_grad():
        out = module.forward_inference({Columns.OBS: torch.as_tensor(np.atleast_2d(obs), dtype=torch.float32)})
        dist = module.get_inference_action_dist_cls().from_logits(out[Columns.ACTION_DIST_INPUTS])
        return dist.to_deterministic().sample().numpy()


def trained_policy_module(
    checkpoint: str | Path,
    observation_space: gym.spaces.Box,
    action_space: gym.spaces.Box,
    hidden: list[int],
    activation: str,
) -> SACMLPTorchRLModule:
    """The policy network of a pretrained bundle (its sha256 checked) or of an algorithm
    checkpoint this suite wrote, in the suite's RLModule (inference only: no critics), built in
    this process without Ray. A checkpoint whose networks do not take these spaces is a
    PolicyMismatch naming the first parameter that differs."""
    from rllib_office.pretrained.bundle import is_bundle, read_bundle
    from rllib_office.rl.initial_weights import checkpoint_weights

    path = Path(checkpoint)
    weights = read_bundle(path)[0] if is_bundle(path) else checkpoint_weights(path)[0]
    if DEFAULT_MODULE_ID not in weights:
        raise PolicyMismatch(f"{path}: no module {DEFAULT_MODULE_ID!r} in it (it has {sorted(weights)})")
    spec = RLModuleSpec(
        module_class=SACMLPTorchRLModule,
        observation_space=observation_space,
        action_space=action_space,
        inference_only=True,
        model_config={**asdict(network_config(hidden, activation)), "twin_q": False},
    )
    module = spec.build()
    given = {k: np.asarray(v) for k, v in weights[DEFAULT_MODULE_ID].items() if k.startswith(POLICY_PARTS)}
    wanted = {k: tuple(v.shape) for k, v in module.state_dict().items()}
    for name, shape in wanted.items():
        have = given[name].shape if name in given else None
        if have != shape:
            raise PolicyMismatch(
                f"{path}: the policy's {name} is {have if have is not None else 'missing'}, where a policy of "
                f"hidden {list(hidden)} on this office's observation ({observation_space.shape[0]} values) has {shape}"
            )
    module.load_state_dict({k: torch.from_numpy(np.array(given[k], np.float32)) for k in wanted}, strict=True)
    return module


class LearnerPolicy:
    """The learner's RLModule and its deterministic action (the squashed Gaussian's mean)."""

    def __init__(self, learner_group: Any) -> None:
        self._learner_group = learner_group

    @property
    def module(self) -> SACMLPTorchRLModule:
        """The learner's RLModule (the newest weights)."""
        (result,) = self._learner_group.foreach_learner(lambda learner: learner.module[DEFAULT_MODULE_ID])
        return result.get()

    def deterministic_actions(self, obs: np.ndarray) -> np.ndarray:
        """The current policy's deterministic actions for `obs` (one row per observation)."""
        return deterministic_actions(self.module, obs)
