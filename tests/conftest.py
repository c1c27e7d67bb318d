"""Shared fixtures: one Ray per test session (2 CPUs), started only by tests that need it."""

from __future__ import annotations

import os

import pytest

os.environ.setdefault("RAY_DEDUP_LOGS", "0")


@pytest.fixture(scope="session")
def ray_session():
    """A local Ray with 2 CPUs for the whole session, shut down at the end."""
    from rllib_office.ray_setup import init_ray

    ray = init_ray(num_cpus=2)
    yield ray
    ray.shutdown()
