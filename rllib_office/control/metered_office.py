"""A real office as the day loop's target office: each day's outcome is the building's, read
from its meter log, instead of the simulator's.

`control.day_loop.DayLoop` deploys a policy's day on its target office: it asks the office for
the day's observation, steps it with the policy's action and hands the step's `info` to the
policy and to the day table. `MeteredOffice` answers those calls from a logged day (the points
the building deployed, its metered kWh per hour, the day's prices): the observation is built as
`OfficeEnv` builds it (the day's prices, yesterday's demand / baseline, the round's day), and the
day's money, carbon, penalty and reward come from `sim.office.Office.outcome`, the one place
money is computed, on the mean worker's demand the meter implies (kWh / (billed_people / 1000)).
So the loop and the policy objects are the protocol's own; only where a day's outcome comes from
changes. Pure numpy.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rllib_office.sim.env import day_info
from rllib_office.sim.office import Office
from rllib_office.sim.scenario import HOURS, Scenario


class MeteredOffice:
    """The target office of a building that logs its days (see the module doc). Before each
    `step`, `expect` sets the pending day's prices and `replay` the outcome the step reports."""

    def __init__(self, scenario: Scenario) -> None:
        self.scenario = scenario
        self.office = Office(scenario)
        self._kwh_per_wh = scenario.billed_people / 1000.0
        self._prices = np.asarray(scenario.tariff_catalogue[0], np.float64)
        self._profile = 0
        self._logged: tuple[np.ndarray, np.ndarray] | None = None
        self._day = 0
        self._prev_demand = np.ones(HOURS)
        self.advised_points: np.ndarray | None = None  # what the policy chose for the last day stepped

    def expect(self, prices: np.ndarray, profile: int = 0) -> None:
        """The pending day's tariff ($/kWh) and its index in the office's catalogue."""
        self._prices = np.asarray(prices, np.float64).copy()
        self._profile = int(profile)

    def replay(self, points: np.ndarray, kwh: np.ndarray) -> None:
        """The pending day's outcome as logged: the points deployed and the metered kWh per hour."""
        self._logged = (np.asarray(points, np.float64).copy(), np.asarray(kwh, np.float64).copy())

    def observation(self) -> np.ndarray:
        """The pending day's observation, part by part as OfficeEnv shows it (float32)."""
        parts = {
            "price": self._prices,
            "prev_demand": self._prev_demand,
            "round_day": np.array([float(self._day)]),
        }
        return np.concatenate([parts[p] for p in self.scenario.observation]).astype(np.float32)

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        """The logged day as OfficeEnv.step reports a day. The points are the building's (what
        its workers saw); the policy's own, from `action`, are kept in `advised_points`."""
        if self._logged is None:
            raise RuntimeError("no logged day to replay: call replay() before each step")
        (points, kwh), self._logged = self._logged, None
        self.advised_points = self.office.points_from_action(np.asarray(action)[None, :])[0]
        demand = kwh / self._kwh_per_wh  # the mean worker's Wh, as the bill counts the office
        out = self.office.outcome(points[None, :], demand[None, :], self._prices)
        info = day_info(out, points, demand, self._day, self._profile)
        self._prev_demand = demand / self.scenario.baseline
        self._day += 1
        terminated = self._day >= self.scenario.episode_days
        return self.observation(), out.reward.item(), terminated, False, info

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        """A new round (episode): day 0, yesterday's demand at baseline, as OfficeEnv resets."""
        self._day = 0
        self._prev_demand = np.ones(HOURS)
        return self.observation(), {}

    def day_state(self) -> dict[str, Any]:
        return {"day": self._day, "prev_demand": self._prev_demand.copy()}

    def set_day_state(self, state: dict[str, Any]) -> None:
        self._day, self._prev_demand = int(state["day"]), np.asarray(state["prev_demand"], np.float64).copy()

    def close(self) -> None:
        pass
