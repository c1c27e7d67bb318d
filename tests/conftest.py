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


# The files whose tests take longest (`pytest --durations=0`, summed per file), longest first.
# scripts/test.sh runs `-n 2 --dist loadfile --no-loadscope-reorder`: xdist hands each worker a
# whole file at a time, in collection order. Collected so, the long files start early and the
# short ones fill in at the end, instead of one long file running alone while the other worker
# waits (xdist's own order, by the number of tests in a file, ran the bucket test last). A file
# not named keeps its place after these; a stale list costs balance, never a test.
LONGEST_FIRST = (
    "test_faults.py",
    "test_storage.py",
    "test_train.py",
    "test_reverse_dagger.py",
    "test_dagger.py",
    "test_offline_algorithms.py",
    "test_sweep.py",
    "test_cluster.py",
    "test_composite_bo.py",
    "test_model_predictive.py",
    "test_blackbox.py",
    "test_interrupt.py",
)


def pytest_collection_modifyitems(config, items):
    """The long files first (LONGEST_FIRST), each file's tests together and in their own order."""
    rank = {name: i for i, name in enumerate(LONGEST_FIRST)}
    items.sort(key=lambda item: rank.get(item.path.name, len(rank)))  # a stable sort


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
