"""Registers the suite's environments with RLlib (Tune's registry) under their gymnasium ids."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
from ray.tune.registry import register_env

from rllib_office.planning import PLANNING_ENV_ID
from rllib_office.sim.env import ENV_ID, OfficeEnv


def _make_office(env_config: dict[str, Any]) -> OfficeEnv:
    return OfficeEnv(**dict(env_config))


def _make_planning(env_config: dict[str, Any]) -> gym.Env:
    """`env_config`: `model` (a saved planning model's folder) and PlanningEnv's keywords.
    Imported here: the planning env needs torch, registering it should not."""
    from rllib_office.planning.env import PlanningEnv

    return PlanningEnv(**dict(env_config))


def register() -> None:
    """Idempotent: Tune's registry overwrites an entry of the same name."""
    register_env(ENV_ID, _make_office)
    register_env(PLANNING_ENV_ID, _make_planning)
