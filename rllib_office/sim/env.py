"""The Social Game office as a gymnasium environment (`rllib_office/OfficeLearn-v0`)."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from rllib_office.errors import ConfigError
from rllib_office.sim.office import DayOutcome, Office
from rllib_office.sim.scenario import HOURS, Scenario, load_scenario

ENV_ID = "rllib_office/OfficeLearn-v0"
# Bound of yesterday's demand / baseline: shifting can pile several hours' parts onto one hour.
PREV_DEMAND_MAX = float(HOURS)


def day_info(out: Any, points: np.ndarray, demand: np.ndarray, day: int, profile: Any) -> dict[str, Any]:
    """The `info` of one day's `step`, from its outcome (a one-day `Office.outcome`): the same
    keys whether the simulator made the day or a meter log did (control.metered_office)."""
    return {
        "points": points,
        "demand_wh": demand,
        "energy_kwh": out.energy_kwh.item(),
        "cost_usd": out.cost_usd.item(),
        "co2_kg": out.co2_kg.item(),
        "penalty": out.penalty.item(),
        "day": day,
        "profile": profile,
    }


class OfficeEnv(gym.Env):
    """A price controller sets tomorrow's 10 hourly points for an office playing a Social Game.

    ## Description
    Each step is one working day (hours 08:00-18:00). The controller's points are shown to the
    workers, who respond per the scenario's response model (docs/simulator.md); the office pays the
    utility's tariff for what it uses.

    ## Action Space
    | shape | dtype | range | meaning |
    |---|---|---|---|
    | (10,) | float32 | [-1, 1] | points `p = points_max / 2 (a + 1)` per hour; clipped; NaN/inf rejected |

    ## Observation Space
    `Box(0, high, (10 k + 1[round_day],), float32)`, the concatenation of the scenario's `observation` parts:
    `price` (the day's tariff, $/kWh), `prev_demand` (yesterday's mean demand / baseline, ones on
    the first day), `round_day` (the day's index within the episode, one value).

    ## Rewards
    `log_cost_regularized`: `-log(dbar . g) - lambda 1[sum(dbar) < d_hat]`; or `log_cost`,
    `neg_cost` (see `rllib_office.sim.office._day_figures`).

    ## Starting State / Episode End
    An episode is `episode_days` days (1, as in the paper), then terminated. The paper's offices
    are deterministic; a scenario's `noise` draws each day's workers, and its `tariffs` catalogue
    each day's tariff (at reset, and after every step for the next day), all from the env's
    generator seeded by `reset(seed=...)`: the same seed gives the same days.

    ## Info
    `points`, `demand_wh`, `energy_kwh`, `cost_usd`, `co2_kg`, `penalty`, `day`, `profile` (the
    index of the day's tariff in the catalogue; 0 for a fixed tariff).

    ## Arguments
    `scenario` (a shipped name, a YAML path or a Scenario) and keyword overrides of any scenario
    field, e.g. `response="linear", multiplier=5, people=20`.

    ## Version History
    - v0: first version (scenarios `paper` and `officelearn-2021`); the harder offices
      (`officelearn-2021-noisy`, `mixed-office`, `officelearn-2021-rtp`) add noise and prices.
    """

    metadata: dict[str, Any] = {"render_modes": []}

    def __init__(self, scenario: str | Scenario = "paper", **overrides: Any) -> None:
        self.scenario = load_scenario(scenario, **overrides)
        self.office = Office(self.scenario)
        self._catalogue = self.scenario.tariff_catalogue
        highs = {
            "price": np.full(HOURS, self.scenario.price_high),
            "prev_demand": np.full(HOURS, PREV_DEMAND_MAX),
            "round_day": np.array([float(self.scenario.episode_days)]),
        }
        high = np.concatenate([highs[part] for part in self.scenario.observation])
        high = high.astype(np.float32)
        self.observation_space = spaces.Box(np.zeros_like(high), high, dtype=np.float32)
        self.action_space = spaces.Box(-1.0, 1.0, (HOURS,), np.float32)
        self._profile = 0
        self._price_obs = self._catalogue[0].astype(np.float32)
        self._day = 0
        self._prev_demand = np.ones(HOURS)
        self._continue_from: dict[str, Any] | None = None  # a generator state the next reset takes

    def _draw_profile(self) -> None:
        """The next day's tariff, uniformly from the catalogue (nothing to draw for a fixed one)."""
        if len(self._catalogue) > 1:
            self._profile = int(self.np_random.integers(len(self._catalogue)))
            self._price_obs = self._catalogue[self._profile].astype(np.float32)

    def _get_obs(self) -> np.ndarray:
        if self.scenario.observation == ("price",):
            return self._price_obs.copy()
        chunks = []
        for part in self.scenario.observation:
            if part == "price":
                chunks.append(self._catalogue[self._profile])
            elif part == "prev_demand":
                chunks.append(self._prev_demand)
            else:
                chunks.append(np.array([float(self._day)]))
        return np.concatenate(chunks).astype(np.float32)

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        if self._continue_from is not None:  # a restored env continues its generator (continue_generator)
            super().reset()
            self.np_random.bit_generator.state, self._continue_from = self._continue_from, None
        else:
            super().reset(seed=seed)
        if options:
            raise ConfigError(f"reset: unknown options {sorted(options)}; this env takes none")
        self._day = 0
        self._prev_demand = np.ones(HOURS)
        self._draw_profile()
        return self._get_obs(), {}

    def continue_generator(self, state: dict[str, Any]) -> None:
        """Make the next reset continue from this generator state (`np_random.bit_generator.state`)
        instead of seeding: a checkpointed env runner's envs, rebuilt on restore and reset with
        the run's seed, then draw the days an uninterrupted run's envs would."""
        self._continue_from = state

    def day_state(self) -> dict[str, Any]:
        """What the office carries from one day to the next: its generator (a noisy office's draws,
        the next price profile's), the episode's day and yesterday's demand, and the price profile
        already drawn for the pending day. A controller that checkpoints its own copy of the office
        saves this, so a resumed run bills the days an uninterrupted one would."""
        return {
            "np_random": self.np_random.bit_generator.state,
            "day": self._day,
            "prev_demand": self._prev_demand.copy(),
            "profile": self._profile,
        }

    def set_day_state(self, state: dict[str, Any]) -> None:
        """Continue from `day_state()` (the env must have been reset once, so its generator exists).
        A state saved before the profile was part of it (the generator itself, no profile) keeps
        this env's profile: such checkpoints resume as they did."""
        rng = state["np_random"]
        self.np_random.bit_generator.state = rng.bit_generator.state if isinstance(rng, np.random.Generator) else rng
        self._day, self._prev_demand = int(state["day"]), np.asarray(state["prev_demand"]).copy()
        if "profile" in state:
            self._profile = int(state["profile"])
            self._price_obs = self._catalogue[self._profile].astype(np.float32)

    def observation(self) -> np.ndarray:
        """The pending day's observation (what the last reset or step returned)."""
        return self._get_obs()

    def day_tariff(self) -> np.ndarray | None:
        """The pending day's tariff ($/kWh, the catalogue's profile the observation shows); None
        for an office of one fixed tariff (its Office bills that one)."""
        return self.scenario.day_tariffs(self._profile)

    def _day_outcome(self, points: np.ndarray) -> DayOutcome:
        """The day's outcome for points (1, 10): the simulator's (the planning env predicts it).

        A noisy office draws the day's workers from the env's generator; the day's tariff is the
        catalogue's profile shown in the observation."""
        rng = self.np_random if self.scenario.noise is not None else None
        return self.office.evaluate(points, rng=rng, tariff=self.day_tariff())

    def step(self, action: np.ndarray):
        a = np.asarray(action)
        if a.shape != (HOURS,):
            raise ConfigError(f"action: expected shape ({HOURS},) (got {a.shape})")
        return self.deploy_points(self.office.points_from_action(a[None, :])[0])

    def deploy_points(self, points: np.ndarray):
        """`step` for the day's points themselves (10,) in [0, points_max], as a building deploys
        them (rllib_office.control.meter_export: a simulated office's meter log)."""
        out = self._day_outcome(np.asarray(points, np.float64).reshape(1, HOURS))
        demand = out.demand_wh[0]
        info = day_info(out, out.points[0], demand, self._day, self._profile)
        self._prev_demand = demand / self.scenario.baseline
        self._day += 1
        self._draw_profile()
        terminated = self._day >= self.scenario.episode_days
        return self._get_obs(), out.reward.item(), terminated, False, info
