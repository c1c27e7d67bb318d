"""A pretrained policy as a model-predictive controller's prior: its deterministic action for
each of the office's tariffs, a plain table handed to planning/ (which never imports Ray).

The bundle's RLModule (rllib_office.pretrained.bundle: its weights, checked by sha256, and the
pretraining's experiment.json for its networks) is built as the suite's SAC builds it
(`SACMLPTorchRLModule`, the model config of `rl.module.network_config`) and asked for its
deterministic action (the squashed Gaussian's mean: `LearnerPolicy.deterministic_actions`) on
the observation the office shows on a day of each tariff. An office's tariffs are finite (one
fixed tariff, or a catalogue's rows), so the table is the whole prior.
"""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import numpy as np
import torch
from ray.rllib.core import DEFAULT_MODULE_ID
from ray.rllib.core.columns import Columns
from ray.rllib.core.rl_module.rl_module import RLModuleSpec

from rllib_office.errors import ConfigError
from rllib_office.pretrained.bundle import read_bundle
from rllib_office.rl.module import SACMLPTorchRLModule, network_config
from rllib_office.sim.env import OfficeEnv
from rllib_office.sim.scenario import Scenario

EXPERIMENT_FILE = "experiment.json"  # the pretraining's experiment, kept in the bundle


def prior_actions(bundle: str | Path, scenario: Scenario) -> np.ndarray:
    """(profiles, 10): the bundle policy's deterministic action on a day of each row of the
    office's tariff catalogue (one row for a fixed tariff), clipped to the action box as the
    office clips what it is given (`Office.points_from_action`)."""
    if tuple(scenario.observation) != ("price",):
        raise ConfigError(
            f"model_predictive.prior: a tariff -> action table needs an office whose observation is [price] "
            f"(got {list(scenario.observation)})"
        )
    weights, _, _ = read_bundle(bundle)
    sac = json.loads((Path(bundle) / EXPERIMENT_FILE).read_text())["sac"]
    env = OfficeEnv(scenario)
    obs_space = env.observation_space
    if len(weights) != 1 or weights.get(DEFAULT_MODULE_ID, {}).get("pi_encoder.net.0.weight") is None:
        raise ConfigError(f"model_predictive.prior: {bundle} holds no single SAC policy {DEFAULT_MODULE_ID!r}")
    obs_dim = weights[DEFAULT_MODULE_ID]["pi_encoder.net.0.weight"].shape[1]
    if obs_dim != obs_space.shape[0]:
        raise ConfigError(
            f"model_predictive.prior: {bundle}'s policy observes {obs_dim} values, "
            f"this office shows {obs_space.shape[0]}"
        )
    config = {**vars(network_config(sac["hidden"], sac["activation"])), "twin_q": bool(sac["twin_q"])}
    module = RLModuleSpec(
        module_class=SACMLPTorchRLModule,
        observation_space=gym.spaces.Box(obs_space.low, obs_space.high, obs_space.shape, np.float32),
        action_space=env.action_space,
        model_config=config,
        inference_only=True,  # the policy's networks alone
    ).build()
    wanted = module.state_dict()
    missing = sorted(set(wanted) - set(weights[DEFAULT_MODULE_ID]))
    if missing:
        raise ConfigError(f"model_predictive.prior: {bundle} lacks the policy's {', '.join(missing)}")
    module.load_state_dict({k: torch.from_numpy(weights[DEFAULT_MODULE_ID][k].copy()) for k in wanted})
    obs = np.asarray(scenario.tariff_catalogue, np.float32)
    with torch.no_grad():
        out = module.forward_inference({Columns.OBS: torch.as_tensor(obs)})
        dist = module.get_inference_action_dist_cls().from_logits(out[Columns.ACTION_DIST_INPUTS])
        mean = dist.to_deterministic().sample().numpy().astype(np.float64)
    return np.clip(mean, env.action_space.low, env.action_space.high)  # what the office deploys of it
