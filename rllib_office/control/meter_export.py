"""A simulated office's meter export: the day log a building would write (control.meter_log),
written from `OfficeEnv`, so the advisor can be driven as a real office drives it and its days
compared with the protocol's run of the same controller and seed.

Each day the office deploys the points it is given (`OfficeEnv.deploy_points`, the simulator's
day) and the export logs that day's date (business days on), points, kWh per hour (the mean
worker's Wh times billed_people / 1000, the office's meter) and prices (the day's tariff); the
office's pending tariff is tomorrow's prices. Seeded as the protocol seeds its target office
(`reset(seed=...)`), so its days are the protocol's for the same points. Pure numpy.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from rllib_office.control.meter_log import MeterDays
from rllib_office.sim.env import OfficeEnv


class SimulatedMeter:
    """An `OfficeEnv` as a building: it deploys given points and exports each day's log row."""

    def __init__(self, office: dict[str, Any], seed: int, first_date: str = "2025-01-06") -> None:
        """`office`: OfficeEnv's keyword arguments (scenario and overrides), reset with `seed`."""
        self.env = OfficeEnv(**office)
        self.env.reset(seed=seed)
        self._kwh_per_wh = self.env.scenario.billed_people / 1000.0
        self._date = np.datetime64(first_date, "D")
        self._date = np.busday_offset(self._date, 0, roll="forward")

    def tomorrow_prices(self) -> np.ndarray:
        """The pending day's tariff ($/kWh): the catalogue's profile drawn, or the fixed tariff."""
        tariff = self.env.day_tariff()
        return np.asarray(self.env.scenario.tariff if tariff is None else tariff, np.float64).copy()

    def deploy(self, points: np.ndarray) -> MeterDays:
        """One day with these points, as its log row."""
        prices = self.tomorrow_prices()
        _, _, terminated, truncated, info = self.env.deploy_points(np.asarray(points, np.float64))
        kwh = np.asarray(info["demand_wh"], np.float64) * self._kwh_per_wh
        day = MeterDays((str(self._date),), np.asarray(info["points"], np.float64)[None], kwh[None], prices[None])
        self._date = np.busday_offset(self._date, 1, roll="forward")
        if terminated or truncated:
            self.env.reset()
        return day
