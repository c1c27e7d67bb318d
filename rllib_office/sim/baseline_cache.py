"""The harder offices' baselines on disk (`paths.cache_dir()/baselines/HASH.json`), so each
exhaustive or CMA-ES search runs once per office: keyed by the scenario's full content, the
oracle's settings and `CACHE_VERSION`.
"""

from __future__ import annotations

import hashlib
import json
import os
from collections.abc import Callable
from dataclasses import asdict
from typing import TYPE_CHECKING, Any

from rllib_office.sim.scenario import Scenario

if TYPE_CHECKING:
    from rllib_office.sim.oracle import OracleSettings

CACHE_VERSION = 4  # bump when a kernel or a search changes what a cached figure would be
Figures = dict[str, dict[str, Any]]  # controller -> its BaselineResult's fields, as JSON holds them


def content_hash(scenario: Scenario, settings: OracleSettings) -> str:
    """sha256 of the scenario's full content, the oracle's settings and CACHE_VERSION."""
    key = {"scenario": scenario.model_dump(mode="json"), "settings": asdict(settings), "version": CACHE_VERSION}
    return hashlib.sha256(json.dumps(key, sort_keys=True).encode()).hexdigest()


def cached(scenario: Scenario, settings: OracleSettings, compute: Callable[[], Figures]) -> Figures:
    """The figures of `scenario` under `settings`: read from the cache, or computed once by
    `compute` and written there."""
    from rllib_office.paths import cache_dir

    path = cache_dir() / "baselines" / f"{content_hash(scenario, settings)}.json"
    if path.exists():
        return json.loads(path.read_text())
    out = compute()
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(f".tmp{os.getpid()}")
    tmp.write_text(json.dumps(out))
    tmp.replace(path)  # atomic: concurrent trials never read half a file
    return out
