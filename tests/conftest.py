"""Shared fixtures: one Ray per test session (2 CPUs), started only by tests that need it; the
moto S3 server of the storage tests."""

from __future__ import annotations

import os

import pytest

os.environ.setdefault("RAY_DEDUP_LOGS", "0")
# One torch (OpenMP) thread per process. Ray sets this in its workers; pytest's own process and the
# training commands the tests start would otherwise take one thread per core and, beside Ray's
# processes on 2 cores, spin against them (an in-process TQC update: 0.2 s with 2 threads on a
# loaded machine, 0.04 s with 1). Set before torch is imported, so its thread pool is made so.
os.environ.setdefault("OMP_NUM_THREADS", "1")


@pytest.fixture
def moto_s3(tmp_path, monkeypatch):
    """A moto S3 server (tests/moto_s3.py) with one bucket, its environment set in this process too
    (a test reads the bucket itself), the stage under tmp_path; stopped at the end."""
    from moto_s3 import MotoS3

    server = MotoS3(tmp_path / "stage")
    for key, value in server.env.items():
        monkeypatch.setenv(key, value)
    try:
        yield server
    finally:
        server.stop()


@pytest.fixture(scope="session")
def ray_session():
    """A local Ray with 2 CPUs for the whole session, shut down at the end."""
    from rllib_office.ray_setup import init_ray

    ray = init_ray(num_cpus=2)
    yield ray
    ray.shutdown()
