"""A variant's days as one-step transitions: the one function the generator and validate share.

With one-day episodes and an observation that does not depend on the day's outcome, every day
of a variant starts from the env's reset observation and ends in the same next observation, so
one real `env.step` gives `new_obs`, `terminated` and `truncated` for all days, and the rewards
of all days come from one batched `Office.evaluate` (the env's own reward computation).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rllib_office.errors import ConfigError
from rllib_office.sim.env import OfficeEnv


@dataclass(frozen=True)
class VariantDays:
    """N days of one variant: per-day rewards, and what every day shares."""

    obs: np.ndarray  # (obs_dim,) float32, before the day
    new_obs: np.ndarray  # (obs_dim,) float32, after it
    rewards: np.ndarray  # (N,) float32
    terminated: bool
    truncated: bool


def check_actions(actions: np.ndarray, env: OfficeEnv, days: int, who: str) -> np.ndarray:
    """The actions as float32 (days, *action shape), finite and inside the action space."""
    space = env.action_space
    a = np.asarray(actions)
    if a.shape != (days, *space.shape):
        raise ConfigError(f"{who}: returned actions of shape {a.shape}; expected {(days, *space.shape)}")
    a = a.astype(space.dtype, copy=False)
    if not np.isfinite(a).all():
        raise ConfigError(f"{who}: returned NaN or inf actions")
    if (a < space.low).any() or (a > space.high).any():
        raise ConfigError(f"{who}: returned actions outside [{space.low.min()}, {space.high.max()}]")
    return a


def variant_days(env: OfficeEnv, actions: np.ndarray) -> VariantDays:
    """The transitions of days with these actions (N, 10) in the env `env` (reset here)."""
    obs, _ = env.reset(seed=0)
    new_obs, first_reward, terminated, truncated, _ = env.step(actions[0])
    office = env.unwrapped.office
    rewards = office.evaluate(office.points_from_action(actions)).reward
    if rewards[0] != first_reward:  # the batched path and env.step must agree exactly
        raise AssertionError(f"Office.evaluate gave {rewards[0]!r}, env.step {first_reward!r}")
    return VariantDays(obs, new_obs, rewards.astype(np.float32), bool(terminated), bool(truncated))
