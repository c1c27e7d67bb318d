"""Scenarios: named, fully explicit presets of the office, loaded from YAML and validated once.

A scenario file (`tune_configs/scenarios/NAME.yaml`) fixes every parameter of the simulation:
people, tariff, the response model and its parameters, reward, lambda, d_hat, cost scale, the
Social Game's cost and the carbon factor. Keyword overrides replace any field; `multiplier=` is
a shorthand for the active response model's multiplier. Every mistake becomes a one-line
`ConfigError` naming the field.
"""

from __future__ import annotations

import math
from functools import cached_property
from pathlib import Path
from typing import Any, Literal

import numpy as np
from pydantic import (
    BaseModel,
    Field,
    ValidationInfo,
    field_validator,
    model_validator,
)

from rllib_office.config_files import ConfigModel, config_path, deep_merge, read_config
from rllib_office.errors import ConfigError, validated
from rllib_office.paths import SCENARIO_DIR

HOURS = 10

ResponseName = Literal[
    "linear",
    "sinusoidal",
    "threshold_exp",
    "curtail_shift",
    "linear_2021",
    "sinusoidal_2021",
    "threshold_exp_2021",
    "curtail_shift_2021",
]
ObservationPart = Literal["price", "prev_demand", "round_day"]
RewardName = Literal["log_cost_regularized", "log_cost", "neg_cost"]


class MultiplierParams(ConfigModel):
    """Points sensitivity m of the linear and sinusoidal models (and the 2021 threshold_exp)."""

    multiplier: float = Field(ge=0.0, allow_inf_nan=False)


class NoParams(ConfigModel):
    """The paper-text threshold_exp model has no parameter."""


class CurtailShiftParams(ConfigModel):
    """Fractions of each hour's baseline that are fixed, curtailable and shiftable."""

    fixed: float = Field(allow_inf_nan=False)
    curtail: float = Field(ge=0.0, le=1.0, allow_inf_nan=False)
    shift: float = Field(ge=0.0, le=1.0, allow_inf_nan=False)
    curtail_hours: int = Field(ge=0, le=HOURS)
    shift_window: int = Field(ge=0, le=HOURS - 1)

    @model_validator(mode="after")
    def _fractions_sum_to_one(self) -> CurtailShiftParams:
        total = self.fixed + self.curtail + self.shift
        if not math.isclose(total, 1.0, abs_tol=1e-9):
            raise ValueError(
                f"fixed + curtail + shift must be 1 (got {self.fixed} + {self.curtail} + {self.shift} = {total:g})"
            )
        return self


class Responses(ConfigModel):
    """Parameters of every response model; the scenario's `response` picks the active one."""

    linear: MultiplierParams
    sinusoidal: MultiplierParams
    threshold_exp: NoParams
    curtail_shift: CurtailShiftParams
    linear_2021: MultiplierParams
    sinusoidal_2021: MultiplierParams
    threshold_exp_2021: MultiplierParams
    curtail_shift_2021: CurtailShiftParams

    @field_validator("curtail_shift")
    @classmethod
    def _paper_fixed_not_negative(cls, v: CurtailShiftParams) -> CurtailShiftParams:
        # Only the published 2021 code runs with a negative fixed part; the paper's text does not.
        if v.fixed < 0:
            raise ValueError(f"fixed must be >= 0 for the paper's curtail_shift (got {v.fixed})")
        return v


def _readonly(values: list[float]) -> np.ndarray:
    a = np.asarray(values, dtype=np.float64)
    a.flags.writeable = False
    return a


class NoiseParams(ConfigModel):
    """Day-to-day noise of each worker (docs/simulator.md, "Harder offices": officelearn-2021-noisy).

    Each day each worker ignores the points with probability `ignore_probability` (its demand
    that day is its baseline), else follows its response; then every hour of every worker is
    multiplied by `exp(sigma z - sigma^2 / 2)`, z ~ N(0, 1), whose mean is 1.
    """

    ignore_probability: float = Field(ge=0.0, le=1.0, allow_inf_nan=False)
    sigma: float = Field(ge=0.0, allow_inf_nan=False)


class WorkerMix(ConfigModel):
    """A mixed office (`response: mixed`): response types by share, a multiplier per worker.

    The office's `people` split by largest remainder of the shares, in the order listed (an
    override merges key by key, so a share of 0 drops a type); every
    worker draws its multiplier uniformly in [multiplier_low, multiplier_high] from `people_seed`
    (curtail_shift workers have no multiplier; theirs is drawn and unused, so the draws of the
    others do not depend on where they are listed).
    """

    shares: dict[ResponseName, float]
    multiplier_low: float = Field(ge=0.0, allow_inf_nan=False)
    multiplier_high: float = Field(ge=0.0, allow_inf_nan=False)

    @field_validator("shares")
    @classmethod
    def _shares(cls, v: dict[str, float]) -> dict[str, float]:
        if not all(math.isfinite(s) and s >= 0 for s in v.values()) or not sum(v.values()) > 0:
            raise ValueError("shares: finite shares >= 0, at least one > 0 (a share of 0 drops that type)")
        return v

    @model_validator(mode="after")
    def _ordered(self) -> WorkerMix:
        if self.multiplier_low > self.multiplier_high:
            raise ValueError(f"multiplier_low ({self.multiplier_low}) exceeds multiplier_high ({self.multiplier_high})")
        return self

    def counts(self, people: int) -> dict[str, int]:
        """Workers per response type: shares rounded by largest remainder, summing to `people`."""
        total = sum(self.shares.values())
        exact = {r: people * s / total for r, s in self.shares.items()}
        counts = {r: math.floor(x) for r, x in exact.items()}
        for r in sorted(exact, key=lambda r: counts[r] - exact[r])[: people - sum(counts.values())]:
            counts[r] += 1
        return counts


class TariffCatalogue(ConfigModel):
    """Real-time prices (officelearn-2021-rtp): `profiles` day tariffs drawn once from `catalogue_seed`.

    Profile k: off-peak price uniform in `offpeak_usd_per_kwh`, and `peak_hours` hours from a
    start drawn uniformly from `peak_starts` at a peak price uniform in `peak_usd_per_kwh`.
    Each day the env draws one profile uniformly from its seeded generator.
    """

    profiles: int = Field(ge=1)
    catalogue_seed: int
    peak_hours: int = Field(ge=1, le=HOURS)
    peak_starts: list[int] = Field(min_length=1)
    offpeak_usd_per_kwh: tuple[float, float]
    peak_usd_per_kwh: tuple[float, float]

    @field_validator("offpeak_usd_per_kwh", "peak_usd_per_kwh")
    @classmethod
    def _range(cls, v: tuple[float, float], info: ValidationInfo) -> tuple[float, float]:
        if not (math.isfinite(v[0]) and math.isfinite(v[1]) and 0 < v[0] <= v[1]):
            raise ValueError(f"{info.field_name} must be [low, high] with 0 < low <= high (got {list(v)})")
        return v

    @model_validator(mode="after")
    def _starts_fit(self) -> TariffCatalogue:
        bad = [s for s in self.peak_starts if not 0 <= s <= HOURS - self.peak_hours]
        if bad:
            raise ValueError(
                f"peak_starts {bad}: no room for a {self.peak_hours}-hour peak; allowed 0..{HOURS - self.peak_hours}"
            )
        return self

    def draw(self) -> np.ndarray:
        """The catalogue (profiles, 10) in $/kWh: per profile a start, an off-peak and a peak price."""
        rng = np.random.default_rng(self.catalogue_seed)
        out = np.empty((self.profiles, HOURS))
        for k in range(self.profiles):
            start = int(rng.choice(self.peak_starts))
            out[k] = rng.uniform(*self.offpeak_usd_per_kwh)
            out[k, start : start + self.peak_hours] = rng.uniform(*self.peak_usd_per_kwh)
        return out


class Scenario(ConfigModel):
    """One office: who works there, what they pay, how they respond, how the controller is scored."""

    name: str
    source: Literal["paper", "officelearn-2021", "extension"]
    description: str = ""
    people: int = Field(ge=1)
    billed_people: float = Field(gt=0.0, allow_inf_nan=False)
    heterogeneity_sd: float = Field(ge=0.0, allow_inf_nan=False)
    people_seed: int = Field(ge=0)
    baseline_wh: list[float]
    floor_fraction: float = Field(ge=0.0, le=1.0, allow_inf_nan=False)
    ceiling_fraction: float = Field(ge=0.0, le=1.0, allow_inf_nan=False)
    tariff_usd_per_kwh: list[float] | None  # None when `tariffs` draws each day's tariff
    points_max: float = Field(gt=0.0, allow_inf_nan=False)
    response: ResponseName | Literal["mixed"]  # mixed: the workers follow `mix`
    responses: Responses
    reward: RewardName
    penalty_lambda: float = Field(ge=0.0, allow_inf_nan=False)
    d_hat_wh: float = Field(ge=0.0, allow_inf_nan=False)
    business_days_per_year: int = Field(ge=1, le=366)
    social_game_usd_per_year: float = Field(ge=0.0, allow_inf_nan=False)
    carbon_lb_per_kwh: float = Field(ge=0.0, allow_inf_nan=False)
    observation: tuple[ObservationPart, ...] = ("price",)
    episode_days: int = Field(ge=1)
    # The harder offices (docs/simulator.md, "Harder offices"); None in the paper's offices.
    noise: NoiseParams | None = None
    mix: WorkerMix | None = None
    tariffs: TariffCatalogue | None = None

    @field_validator("baseline_wh", "tariff_usd_per_kwh")
    @classmethod
    def _hourly_positive(cls, v: list[float] | None, info: ValidationInfo) -> list[float] | None:
        if v is None:
            return v
        if len(v) != HOURS:
            raise ValueError(f"{info.field_name} needs {HOURS} hourly values (got {len(v)})")
        if not all(math.isfinite(x) and x > 0 for x in v):
            raise ValueError(f"{info.field_name} values must be finite and > 0")
        return v

    @field_validator("observation")
    @classmethod
    def _observation(cls, v: tuple[str, ...]) -> tuple[str, ...]:
        if not v or len(set(v)) != len(v):
            raise ValueError("observation must list one or more distinct parts")
        return v

    @model_validator(mode="after")
    def _floor_below_ceiling(self) -> Scenario:
        if self.floor_fraction >= self.ceiling_fraction:
            raise ValueError(
                f"floor_fraction ({self.floor_fraction}) must be below ceiling_fraction ({self.ceiling_fraction})"
            )
        return self

    @model_validator(mode="after")
    def _one_tariff_source(self) -> Scenario:
        if (self.tariff_usd_per_kwh is None) == (self.tariffs is None):
            raise ValueError("give exactly one of tariff_usd_per_kwh (a fixed tariff) and tariffs (a catalogue)")
        return self

    @model_validator(mode="after")
    def _mix_with_mixed(self) -> Scenario:
        if (self.response == "mixed") != (self.mix is not None):
            raise ValueError("response: mixed needs a `mix`, and a `mix` needs response: mixed")
        return self

    # -- derived views (never stored twice) -------------------------------------------------
    @cached_property
    def baseline(self) -> np.ndarray:
        return _readonly(self.baseline_wh)

    @cached_property
    def tariff(self) -> np.ndarray:
        """The fixed tariff; a scenario with a catalogue has none (use `tariff_catalogue`)."""
        if self.tariff_usd_per_kwh is None:
            raise ConfigError(
                f"scenario {self.name!r}: draws each day's tariff from `tariffs`; it has no single tariff_usd_per_kwh"
            )
        return _readonly(self.tariff_usd_per_kwh)

    @cached_property
    def tariff_catalogue(self) -> np.ndarray:
        """Every tariff a day can have (K, 10): the catalogue, or the fixed tariff as K = 1."""
        if self.tariffs is None:
            return _readonly([self.tariff_usd_per_kwh])
        cat = self.tariffs.draw()
        cat.flags.writeable = False
        return cat

    def day_tariffs(self, profiles: np.ndarray | int) -> np.ndarray | None:
        """The tariffs of days by their catalogue indices (an int: one day's (10,); an array:
        (N, 10)); None for a scenario of one fixed tariff (its Office bills that one)."""
        if self.tariffs is None:
            return None
        return self.tariff_catalogue[np.asarray(profiles, np.int64)]

    @property
    def price_high(self) -> float:
        """The highest price a day can have: the observation's bound (a catalogue's whole range,
        so every catalogue drawn from the same ranges has the same observation space)."""
        if self.tariffs is None:
            return float(self.tariff.max())
        return float(max(self.tariffs.peak_usd_per_kwh[1], self.tariffs.offpeak_usd_per_kwh[1]))

    @property
    def response_params(self) -> BaseModel:
        if self.response == "mixed":
            raise ConfigError(f"scenario {self.name!r}: response 'mixed' has per-worker parameters (see `mix`)")
        return getattr(self.responses, self.response)

    @property
    def kg_co2_per_kwh(self) -> float:
        return self.carbon_lb_per_kwh * LB_TO_KG


LB_TO_KG = 0.45359237  # exact, by the international avoirdupois pound


def _apply_overrides(data: dict[str, Any], overrides: dict[str, Any], source: str) -> None:
    allowed = set(Scenario.model_fields) | {"multiplier"}
    for key, value in overrides.items():
        if key not in allowed:
            raise ConfigError(f"{source}: unknown override {key!r}; allowed: {', '.join(sorted(allowed))}")
        if key == "multiplier":
            continue
        # Nested mappings merge key by key (`responses={"curtail_shift_2021": {"shift": 0.5}}`
        # changes one parameter), as `extends:` and `--set` do.
        both = isinstance(value, dict) and isinstance(data.get(key), dict)
        data[key] = deep_merge(data[key], value) if both else value
    if "multiplier" in overrides:
        active = data.get("response")
        params = data.get("responses", {}).get(active)
        if not isinstance(params, dict) or "multiplier" not in params:
            with_m = [n for n, p in data.get("responses", {}).items() if "multiplier" in (p or {})]
            raise ConfigError(
                f"{source}: multiplier: response {active!r} has no multiplier; models with one: {', '.join(with_m)}"
            )
        data["responses"] = {**data["responses"], active: {**params, "multiplier": overrides["multiplier"]}}


def load_scenario(scenario: str | Path | Scenario = "paper", **overrides: Any) -> Scenario:
    """A validated Scenario from a shipped name, a YAML path or a Scenario, with field overrides."""
    if isinstance(scenario, Scenario):
        data = scenario.model_dump()
        source = f"scenario {scenario.name!r}"
    else:
        path = config_path(scenario, SCENARIO_DIR, "scenario", noun="scenario")
        data = read_config(path)
        source = f"scenario {data.get('name', path.stem)!r}"
    _apply_overrides(data, overrides, source)
    return validated(Scenario, data, source)


class OfficeChoice(ConfigModel):
    """The office a run config names (a scenario and its field overrides), loaded once.

    Every config that runs on an office (an experiment, a black-box run) names it so; `office`
    is the validated Scenario, read from its file at the first use and kept, so the checks at the
    edge, the controllers and the run's summary all use the one it was validated as.
    """

    scenario: str
    scenario_overrides: dict[str, Any] = Field(default_factory=dict)

    @cached_property
    def office(self) -> Scenario:
        return load_scenario(self.scenario, **self.scenario_overrides)

    def model_copy(self, *, update: dict[str, Any] | None = None, deep: bool = False) -> OfficeChoice:
        """A copy; one that names another office loads that one (the kept office is dropped)."""
        copy = super().model_copy(update=update, deep=deep)
        if update and {"scenario", "scenario_overrides"} & set(update):
            copy.__dict__.pop("office", None)
        return copy


def price_part(scenario: Scenario, obs: np.ndarray) -> np.ndarray:
    """The day's tariff from its observation: the `price` part, as the office's tariff (the
    catalogue's row, or the fixed tariff, that the float32 observation shows; a price the office
    does not have is taken as shown). The fixed tariff where the observation shows no price."""
    obs = np.asarray(obs, np.float64).reshape(-1)
    start = 0
    for part in scenario.observation:
        size = 1 if part == "round_day" else HOURS
        if part == "price":
            shown = obs[start : start + size]
            catalogue = scenario.tariff_catalogue
            same = np.flatnonzero((catalogue.astype(np.float32) == shown.astype(np.float32)).all(axis=1))
            return np.array(catalogue[same[0]] if len(same) else shown, np.float64)
        start += size
    return np.asarray(scenario.tariff, np.float64).copy()  # no price shown: one fixed tariff (validated)
