"""Dataset configs (`tune_configs/datasets/NAME.yaml`): what to simulate, validated once.

A config names the source scenario, the response types and their shares of the transitions,
the range of every randomized scenario parameter, the number of transitions, how they are cut
into environment variants, shards and files, the behaviour policy and the seed. Every mistake is
a one-line ConfigError naming the field, raised before any work starts.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, Literal

from pydantic import (
    Field,
    ValidationInfo,
    field_validator,
    model_validator,
)

from rllib_office.config_files import ConfigModel, config_path, read_config
from rllib_office.data.behaviour import check_options, get_behaviour
from rllib_office.data.schema import Format
from rllib_office.errors import ConfigError, validated
from rllib_office.paths import DATASET_CONFIG_DIR
from rllib_office.sim.scenario import ResponseName, Scenario, load_scenario

# Observation parts the dataset can write without stepping each day: they do not depend on the
# day's outcome, so `obs` and `new_obs` are the same for every day of a variant.
OUTCOME_FREE_OBSERVATIONS = frozenset({"price", "round_day"})


class Uniform(ConfigModel):
    """A parameter drawn once per environment variant, uniformly in [low, high]."""

    distribution: Literal["uniform"] = "uniform"
    low: float = Field(allow_inf_nan=False)
    high: float = Field(allow_inf_nan=False)

    @model_validator(mode="after")
    def _ordered(self) -> Uniform:
        if self.low > self.high:
            raise ValueError(f"low ({self.low}) must not exceed high ({self.high})")
        return self


class BehaviourSpec(ConfigModel):
    """Which registered behaviour chooses the actions, and its options."""

    name: str
    options: dict[str, Any] = Field(default_factory=dict)

    @field_validator("name")
    @classmethod
    def _registered(cls, v: str) -> str:
        get_behaviour(v)
        return v

    @field_validator("options")
    @classmethod
    def _options(cls, v: dict[str, Any], info: ValidationInfo) -> dict[str, Any]:
        name = info.data.get("name")
        return v if name is None else check_options(name, v)


class DatasetConfig(ConfigModel):
    """One dataset, fully determined: the same config gives the same bytes."""

    id: str = Field(pattern=r"^[a-z0-9][a-z0-9_.-]*$")
    version: int = Field(ge=1)
    description: str = ""
    scenario: str  # a shipped scenario name or a YAML path; its full config goes in metadata
    responses: dict[ResponseName, float]  # response type -> share of the transitions
    randomize: dict[str, Uniform] = Field(default_factory=dict)  # scenario parameter -> its range
    transitions: int = Field(ge=1)
    days_per_variant: int = Field(ge=1)  # days (rows) drawn from each environment variant
    variants_per_shard: int = Field(ge=1)  # one Ray task per shard
    rows_per_file: int = Field(ge=1)  # bounds each file's size
    format: Format = "parquet"
    shuffle: bool = True  # interleave a shard's rows, so every file mixes variants and responses
    behaviour: BehaviourSpec
    seed: int = Field(ge=0)
    # A scenario with a tariff catalogue (officelearn-2021-rtp): each variant draws one profile of
    # its own from the catalogue's ranges (a seed from the variant's parameter stream).
    tariff_per_variant: bool = False

    @field_validator("behaviour", mode="before")
    @classmethod
    def _behaviour_by_name(cls, v: Any) -> Any:
        return {"name": v} if isinstance(v, str) else v

    @field_validator("responses")
    @classmethod
    def _shares(cls, v: dict[str, float]) -> dict[str, float]:
        if not v:
            raise ValueError("name at least one response type")
        if not all(math.isfinite(s) and s > 0 for s in v.values()):
            raise ValueError("shares must be finite and > 0")
        return v

    @model_validator(mode="after")
    def _every_response_gets_a_day(self) -> DatasetConfig:
        counts = self.counts_per_response()
        empty = [r for r, n in counts.items() if n == 0]
        if empty:
            raise ValueError(f"transitions ({self.transitions}) leaves no day for {', '.join(empty)}")
        return self

    def counts_per_response(self) -> dict[str, int]:
        """Transitions per response type: shares rounded by largest remainder, summing exactly."""
        total = sum(self.responses.values())
        exact = {r: self.transitions * s / total for r, s in self.responses.items()}
        counts = {r: math.floor(x) for r, x in exact.items()}
        left = self.transitions - sum(counts.values())
        for r in sorted(exact, key=lambda r: counts[r] - exact[r])[:left]:
            counts[r] += 1
        return counts

    def source_scenario(self) -> Scenario:
        return load_scenario(self.scenario)


def check_against_scenario(config: DatasetConfig, source: str) -> Scenario:
    """The source scenario, once every response and both ends of every range build a variant."""
    base = config.source_scenario()
    if base.episode_days != 1:
        raise ConfigError(
            f"{source}: scenario {base.name!r} has episode_days {base.episode_days}; "
            "datasets hold one-day episodes (episode_days: 1)"
        )
    if base.noise is not None:
        raise ConfigError(
            f"{source}: scenario {base.name!r} has noisy workers; datasets hold deterministic days "
            "(use its noiseless office, e.g. officelearn-2021)"
        )
    many = base.tariffs is not None and base.tariffs.profiles > 1
    if many and not config.tariff_per_variant:
        raise ConfigError(
            f"{source}: scenario {base.name!r} draws each day's tariff from {base.tariffs.profiles} profiles; "
            "datasets hold one tariff per variant: set tariff_per_variant: true"
        )
    if config.tariff_per_variant and base.tariffs is None:
        raise ConfigError(
            f"{source}: tariff_per_variant: scenario {base.name!r} has a fixed tariff; "
            "it needs a scenario with `tariffs` (e.g. officelearn-2021-rtp)"
        )
    unsupported = sorted(set(base.observation) - OUTCOME_FREE_OBSERVATIONS)
    if unsupported:
        raise ConfigError(
            f"{source}: scenario {base.name!r} observes {', '.join(unsupported)}, which depends on "
            f"the day's outcome; datasets support {', '.join(sorted(OUTCOME_FREE_OBSERVATIONS))}"
        )
    allowed = {"multiplier"} | {n for n, f in Scenario.model_fields.items() if f.annotation is float}
    for param, dist in config.randomize.items():
        if param not in allowed:
            raise ConfigError(
                f"{source}: randomize.{param}: not a float scenario parameter; allowed: {', '.join(sorted(allowed))}"
            )
        for response in config.responses:
            for value in (dist.low, dist.high):
                load_scenario(base, response=response, **{param: value})
    return base


def load_dataset_config(config: str | Path | DatasetConfig, **overrides: Any) -> DatasetConfig:
    """A validated config from a shipped name, a YAML path or a config, with field overrides."""
    if isinstance(config, DatasetConfig):
        data, source = config.model_dump(), f"dataset config {config.id!r}"
    else:
        path = config_path(config, DATASET_CONFIG_DIR, "dataset config")
        data = read_config(path)
        source = f"dataset config {str(path)!r}"
    unknown = set(overrides) - set(DatasetConfig.model_fields)
    if unknown:
        raise ConfigError(f"{source}: unknown override {', '.join(sorted(unknown))}")
    checked = validated(DatasetConfig, {**data, **overrides}, source)
    check_against_scenario(checked, source)
    return checked
