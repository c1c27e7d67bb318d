"""Starting Ray for users: quiet about Ray's own noise, loud about real errors."""

from __future__ import annotations

import logging
import os
import warnings
from typing import Any

# Set before ray is imported anywhere in this process (and inherited by its workers).
_QUIET_ENV = {
    "RAY_DEDUP_LOGS": "1",
    "RAY_AIR_NEW_OUTPUT": "0",
    "RAY_DATA_DISABLE_PROGRESS_BARS": "1",
    "RAY_USAGE_STATS_ENABLED": "0",
    "PYTHONWARNINGS": "ignore::DeprecationWarning",
}


def quiet_ray() -> None:
    """Silence the messages a user cannot act on (deprecations, GPU probes, progress lines)."""
    for key, value in _QUIET_ENV.items():
        os.environ.setdefault(key, value)
    warnings.filterwarnings("ignore", category=DeprecationWarning)
    from rllib_office import noise

    noise.install()


def init_ray(num_cpus: int | None = None, address: str | None = None, **kwargs: Any):
    """ray.init, quietly, with the package on every worker's path; returns the ray module."""
    quiet_ray()
    import ray

    if not ray.is_initialized():
        ray.init(
            num_cpus=num_cpus,
            address=address,
            include_dashboard=False,
            log_to_driver=True,
            logging_level=logging.ERROR,
            configure_logging=True,
            **kwargs,
        )
    return ray
