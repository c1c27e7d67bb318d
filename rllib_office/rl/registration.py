"""Registers the suite's environments with RLlib (Tune's registry) under their gymnasium ids."""

from __future__ import annotations

from typing import Any

from ray.tune.registry import register_env

from rllib_office.sim.env import ENV_ID, OfficeEnv


def _make_office(env_config: dict[str, Any]) -> OfficeEnv:
    return OfficeEnv(**dict(env_config))


def register() -> None:
    """Idempotent: Tune's registry overwrites an entry of the same name."""
    register_env(ENV_ID, _make_office)
