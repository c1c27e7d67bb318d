"""One training iteration's real days, as SAC learns from them and as the day table logs them.

Whoever deploys the days (the env runners, or the driver when Reverse DAgger's model screens
them) adds each one here: the transition for the replay buffer, its row in the day table, and
the points and demand the planning model is fit on. One builder, so both paths give the same
columns, rows and model data.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from ray.rllib.core.columns import Columns

from rllib_office.control.tables import RowLog, day_row


class DayBatch:
    """Real days as they are deployed: transitions, day-table rows, bills, points and demand."""

    def __init__(self, day_log: RowLog, iteration: int) -> None:
        self.day_log = day_log
        self.iteration = iteration
        self._obs: list[np.ndarray] = []
        self._actions: list[np.ndarray] = []
        self._rewards: list[float] = []
        self._next_obs: list[np.ndarray] = []
        self._terminateds: list[bool] = []
        self.costs: list[float] = []
        self._points: list[np.ndarray] = []
        self._demand: list[np.ndarray] = []
        self._profiles: list[int] = []

    def __len__(self) -> int:
        return len(self.costs)

    def add(self, obs: Any, action: Any, reward: float, next_obs: Any, terminated: bool, info: dict[str, Any]) -> None:
        """One deployed day: its transition, and its row (day = the real days logged so far)."""
        self._obs.append(np.asarray(obs, np.float32))
        self._actions.append(np.asarray(action, np.float32))
        self._rewards.append(float(reward))
        self._next_obs.append(np.asarray(next_obs, np.float32))
        self._terminateds.append(bool(terminated))
        self.day_log.append(**day_row(len(self.day_log), self.iteration, info, reward))
        self.costs.append(float(info["cost_usd"]))
        self._points.append(info["points"])
        self._demand.append(info["demand_wh"])
        self._profiles.append(int(info["profile"]))

    def add_episodes(self, episodes: list[Any]) -> None:
        """The env runners' episode chunks, one day per env step."""
        for ep in episodes:
            obs = np.asarray(ep.get_observations(), np.float32)
            infos, rewards = ep.get_infos(), ep.get_rewards()
            for t in range(len(ep)):
                terminated = bool(ep.is_terminated and t == len(ep) - 1)
                self.add(obs[t], ep.get_actions(t), rewards[t], obs[t + 1], terminated, infos[t + 1])

    def columns(self) -> dict[str, np.ndarray]:
        """The transitions, as the replay buffer's columns."""
        return {
            Columns.OBS: np.stack(self._obs),
            Columns.ACTIONS: np.stack(self._actions),
            Columns.REWARDS: np.asarray(self._rewards, np.float32),
            Columns.NEXT_OBS: np.stack(self._next_obs),
            Columns.TERMINATEDS: np.asarray(self._terminateds, np.bool_),
        }

    def model_data(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The days' points and per-person demand (what the planning model is fit on), and each
        day's tariff as its index in the office's catalogue (what a predicted bill is billed at)."""
        return np.stack(self._points), np.stack(self._demand), np.asarray(self._profiles, np.int64)
