"""Moved to `rllib_office.ray_setup` (the data generator starts Ray too, and sits below
orchestration); this name stays for code written against it."""

from rllib_office.ray_setup import _QUIET_ENV, init_ray, quiet_ray

__all__ = ["_QUIET_ENV", "init_ray", "quiet_ray"]
