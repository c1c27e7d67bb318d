"""Drops Ray's messages that a user of the suite cannot act on; everything else passes.

Installed when the package is imported, so it runs in Ray's worker processes too (they import
the package to unpickle the suite's classes). Only records whose text matches one of the
patterns below are dropped: real warnings and every error still reach the user.
"""

from __future__ import annotations

import logging
import re
import warnings

NOISE = re.compile(
    "|".join(
        [
            r"You are running \w+ on the new API stack",
            r"RLModule\(config=\[RLModuleConfig object\]\)",
            r"Install gputil for GPU system monitoring",
            r"Checkpoint successfully created at",
            r"`\w+` has been deprecated. Use `",
            r"Trainable\.setup took [\d.]+ seconds",  # a sweep trial builds its Algorithm: seconds, by design
        ]
    )
)


class _DropNoise(logging.Filter):
    def filter(self, record: logging.LogRecord) -> bool:
        try:
            return not NOISE.search(record.getMessage())
        except Exception:  # a record that cannot format itself is not ours to judge
            return True


_FILTER = _DropNoise()

# The loggers that emit the patterns above (a logger's filter sees the records it emits itself).
SOURCES = (
    "ray.rllib.algorithms.sac.sac",
    "ray.rllib.algorithms.algorithm_config",
    "ray._common.deprecation",
    "ray.rllib.utils.deprecation",
    "ray.tune.utils.util",
    "ray.train._internal.storage",
    "ray.train.v2._internal.execution.storage",
    "ray.tune.trainable.trainable",
)


def install() -> None:
    """Attach the filter to Ray's loggers (and their handlers) and to Python's warnings."""
    for name in ("ray", *SOURCES):
        logger = logging.getLogger(name)
        if _FILTER not in logger.filters:
            logger.addFilter(_FILTER)
        for handler in logger.handlers:
            if _FILTER not in handler.filters:
                handler.addFilter(_FILTER)
    root = logging.getLogger()
    for handler in root.handlers:
        if _FILTER not in handler.filters:
            handler.addFilter(_FILTER)
    warnings.filterwarnings("ignore", message=r".*RLModule\(config=")
    # RLlib re-registers its own env wrapper id with gymnasium in every env runner it builds.
    warnings.filterwarnings("ignore", message=r".*Overriding environment rllib-single-agent-env")
