"""A pretrained policy as a model-predictive controller's prior: its deterministic action for
each of the office's tariffs, a plain table handed to planning/ (which never imports Ray).

The bundle's policy network (its weights checked by sha256, its sizes from the pretraining's
experiment.json) is built by `rl.policy.trained_policy_module`, the advisor's loader too, and
asked for its deterministic action (`rl.policy.deterministic_actions`) on the observation the
office shows on a day of each tariff. An office's tariffs are finite (one
fixed tariff, or a catalogue's rows), so the table is the whole prior.
"""

from __future__ import annotations

import json
from pathlib import Path

import gymnasium as gym
import numpy as np

from rllib_office.errors import ConfigError
from rllib_office.rl.policy import PolicyMismatch, deterministic_actions, trained_policy_module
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
    sac = json.loads((Path(bundle) / EXPERIMENT_FILE).read_text())["sac"]
    env = OfficeEnv(scenario)
    space = env.observation_space
    try:
        module = trained_policy_module(
            bundle, gym.spaces.Box(space.low, space.high, space.shape, np.float32), env.action_space,
            sac["hidden"], sac["activation"],
        )  # fmt: skip
    except PolicyMismatch as exc:
        raise ConfigError(f"model_predictive.prior: {exc}") from None
    mean = deterministic_actions(module, np.asarray(scenario.tariff_catalogue, np.float32)).astype(np.float64)
    return np.clip(mean, env.action_space.low, env.action_space.high)  # what the office deploys of it
