"""From a config to work: the environment variants, their random streams, and the shards.

Every variant's parameters and actions come from its own `SeedSequence(seed, spawn_key=(stream,
variant))`, so a dataset's content depends on the config alone: not on the number of workers,
nor on which worker ran which shard. Only the row order within a shard (the shuffle) depends on
the shard layout, and that layout is itself a config value (`variants_per_shard`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from rllib_office.data.config import DatasetConfig
from rllib_office.sim.scenario import Scenario, load_scenario

# Independent random streams, the first entry of each spawn key.
PARAMS_STREAM, BEHAVIOUR_STREAM, SHUFFLE_STREAM = 0, 1, 2


def stream(seed: int, kind: int, index: int) -> np.random.Generator:
    """The generator of one stream (params or behaviour of a variant, shuffle of a shard)."""
    return np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(kind, index)))


@dataclass(frozen=True)
class Variant:
    """One environment instance: the source scenario with these overrides, simulated `days` days."""

    index: int
    response: str
    days: int
    params: dict[str, float] = field(default_factory=dict)  # the randomized parameters' values
    tariff_seed: int | None = None  # `tariff_per_variant`: the seed of this variant's one profile

    def overrides(self) -> dict[str, Any]:
        out: dict[str, Any] = {"response": self.response, **self.params}
        if self.tariff_seed is not None:  # a catalogue of one profile, drawn from the scenario's ranges
            out["tariffs"] = {"profiles": 1, "catalogue_seed": self.tariff_seed}
        return out

    def scenario(self, base: Scenario) -> Scenario:
        return load_scenario(base, **self.overrides())

    def as_dict(self) -> dict[str, Any]:
        d = {"variant": self.index, "response": self.response, "days": self.days, "params": self.params}
        if self.tariff_seed is not None:
            d["tariff_seed"] = self.tariff_seed
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Variant:
        seed = d.get("tariff_seed")
        return cls(int(d["variant"]), str(d["response"]), int(d["days"]), dict(d["params"]), seed)


def plan_variants(config: DatasetConfig, base: Scenario) -> list[Variant]:
    """The variants, response by response in config order; each one's scenario is validated here.

    A response's transitions fill variants of `days_per_variant` days; its last variant holds
    the remainder.
    """
    variants: list[Variant] = []
    for response, count in config.counts_per_response().items():
        for k in range(math.ceil(count / config.days_per_variant)):
            index = len(variants)
            rng = stream(config.seed, PARAMS_STREAM, index)
            params = {name: float(rng.uniform(d.low, d.high)) for name, d in config.randomize.items()}
            tariff_seed = int(rng.integers(2**31)) if config.tariff_per_variant else None
            days = min(config.days_per_variant, count - k * config.days_per_variant)
            variant = Variant(index, response, days, params, tariff_seed)
            variant.scenario(base)  # a ConfigError now rather than inside a worker
            variants.append(variant)
    return variants


def plan_shards(config: DatasetConfig, variants: list[Variant]) -> list[tuple[Variant, ...]]:
    """Round-robin: shard s holds variants s, s + S, s + 2S, ... so each shard mixes responses."""
    n = math.ceil(len(variants) / config.variants_per_shard)
    return [tuple(variants[s::n]) for s in range(n)]
