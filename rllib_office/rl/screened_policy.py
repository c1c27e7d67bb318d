"""A trained policy deployed day by day through the model screen (experiment kind `screened_policy`).

The policy is a SAC-kind run's checkpoint or a pretrained bundle (the experiment's `init_from`):
its policy network loaded into the suite's RLModule (`rl.policy.trained_policy_module`, without
starting Ray), and each day its deterministic action for the day's observation
(`rl.policy.deterministic_actions`, the action the protocol's evaluations deploy, clipped to the
action box as the env runners clip it). It does not train: the run learns nothing but its screen.

Each day, with g the day's tariff (the observation's price part):
- before the online ensemble's first fit (`first_fit_days` days in) the screen has no model:
  the days alternate the policy's action, unscreened (role `unscreened`, the first day), and
  TOU's points (role `first_days_tou`), so the first fit has seen both points the screen then
  compares. On a fixed tariff the deterministic policy deploys one point: with its days alone
  every member predicts that day's demand for any points (a member's prediction is clipped to
  the range of its training days), TOU's bill equals the policy's and the screen passes whatever
  the office does; with TOU's days alone it fails whatever the policy would save;
- after: `planning.screen.ScreenRule`'s pessimistic bound of the policy's action against TOU's
  points of g over all members (each member's bill of either, `Office.outcome` of its predicted
  demand): the action is deployed if it passes (role `policy`), else TOU's points (role
  `screened_out`): an action that fails is never deployed.
The ensemble (`planning.ensemble.OnlineEnsemble`) learns from the days deployed, as the
model-predictive planner's does. `best_action` (the evaluation's) is the same choice. The state
pickles without the network (the checkpoint is read again, its sha256 checked for a bundle), so a
restored run deploys exactly the days an uninterrupted one would.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np

from rllib_office.control.controller import Deploy
from rllib_office.control.day_loop import DayLoop, DayLoopSchedule
from rllib_office.planning.day_results import SCREENED_OUT
from rllib_office.planning.ensemble import EnsembleConfig, OnlineEnsemble
from rllib_office.planning.screen import DEPLOYED_CANDIDATE, ScreenRule
from rllib_office.rl.policy import deterministic_actions, trained_policy_module
from rllib_office.rl.screened_policy_options import ScreenedPolicyOptions
from rllib_office.sim.baselines import tou_action
from rllib_office.sim.env import OfficeEnv
from rllib_office.sim.office import Office
from rllib_office.sim.scenario import HOURS, OfficeChoice, Scenario, price_part

# Deploy.role of a day (the module doc)
UNSCREENED, FIRST_DAYS_TOU, POLICY, SCREENED_OUT_ROLE = "unscreened", "first_days_tou", "policy", "screened_out"
UNSCREENED_DAYS = "unscreened_days"  # result key beside the screen's


class ScreenedPolicy:
    """The day policy of the module doc."""

    def __init__(
        self,
        options: ScreenedPolicyOptions,
        ensemble: EnsembleConfig,
        scenario: Scenario,
        checkpoint: str,
        networks: tuple[list[int], str],
        spaces: tuple[gym.spaces.Box, gym.spaces.Box],
    ) -> None:
        """`checkpoint`: the bundle or algorithm checkpoint (a local path); `networks`: its run's
        hidden sizes and activation; `spaces`: the office's observation and action spaces."""
        self.options = options
        self.scenario = scenario
        self.checkpoint = checkpoint
        self.networks = networks
        self.spaces = spaces
        self.online = OnlineEnsemble(ensemble)
        self.screen = ScreenRule(candidates=1, kappa=options.kappa)
        self.days = 0
        self.unscreened = 0
        self.screened_out = 0
        self._open: Deploy | None = None
        self._load()

    def _load(self) -> None:
        self.office = Office(self.scenario)  # bills predicted demand only (Office.outcome), never the workers
        hidden, activation = self.networks
        self.module = trained_policy_module(self.checkpoint, *self.spaces, hidden, activation)

    # -- the pieces ----------------------------------------------------------------------------
    def action(self, obs: np.ndarray) -> np.ndarray:
        """The policy's deterministic action for the day's observation, in the action box."""
        a = deterministic_actions(self.module, np.asarray(obs, np.float32))[0]
        return np.clip(np.asarray(a, np.float64), -1.0, 1.0)

    def member_bills(self, actions: np.ndarray, tariff: np.ndarray) -> np.ndarray:
        """Each member's predicted bill (K, N) of actions (N, 10) under the day's tariff."""
        points = self.office.points_from_action(np.atleast_2d(actions))
        demand = self.online.ensemble.predict_all(points)  # (K, N, 10)
        k, n = demand.shape[:2]
        cost = self.office.outcome(
            np.repeat(points[None], k, 0).reshape(k * n, HOURS), demand.reshape(k * n, HOURS), tariff
        )
        return cost.cost_usd.reshape(k, n)

    def choose(self, obs: np.ndarray) -> Deploy:
        """The policy's action if it passes the screen, else TOU's (before the first fit, the
        policy's action: what the evaluation deploys); changes nothing."""
        tariff = price_part(self.scenario, obs)
        a = self.action(obs)
        if self.online.ensemble is None:
            return Deploy(a, UNSCREENED)
        tou = self._tou(tariff)
        bills = self.member_bills(np.stack([a, tou]), tariff)
        bound = float(self.screen.bounds(bills[:, :1], bills[:, 1])[0])
        role, _ = self.screen.choose(np.array([bound]), math.inf)
        return Deploy(a, POLICY) if role == DEPLOYED_CANDIDATE else Deploy(tou, SCREENED_OUT_ROLE)

    def _tou(self, tariff: np.ndarray) -> np.ndarray:
        return np.asarray(tou_action(self.scenario, tariff), np.float64)

    # -- the seam --------------------------------------------------------------------------------
    def next_day(self, obs: np.ndarray) -> Deploy:
        """The screen's choice; before the first fit, the policy's action and TOU's on alternate days."""
        if self._open is not None:
            raise RuntimeError("the previous day was not observed")
        if self.online.ensemble is None and self.days % 2:
            d = Deploy(self._tou(price_part(self.scenario, obs)), FIRST_DAYS_TOU)
        else:
            d = self.choose(obs)
        self.unscreened += int(d.role == UNSCREENED)
        self.screened_out += int(d.role == SCREENED_OUT_ROLE)
        self._open = d
        return d

    def observe(self, outcome: Mapping[str, Any]) -> None:
        """The open day's outcome: its points and demand (and tariff profile) join the ensemble's days."""
        if self._open is None:
            raise RuntimeError("no day is open")
        self._open = None
        self.days += 1
        self.online.add_outcome(outcome)

    def best_action(self, obs: np.ndarray) -> np.ndarray:
        """The screen's choice (before the first fit, the policy's action): the evaluation deploys it."""
        return self.choose(obs).action

    def metrics(self) -> dict[str, float]:
        return {
            **self.online.metrics(),
            SCREENED_OUT: float(self.screened_out),
            UNSCREENED_DAYS: float(self.unscreened),
        }

    # -- state -----------------------------------------------------------------------------------
    def __getstate__(self) -> dict[str, Any]:
        if self._open is not None:
            raise RuntimeError("a day is open: checkpoint between days only")
        state = self.__dict__.copy()
        state["online"] = (self.online.config, self.online.get_state())
        state.pop("office")
        state.pop("module")
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        config, ensemble = state.pop("online")
        self.__dict__.update(state)
        self.online = OnlineEnsemble(config)
        self.online.set_state(ensemble)
        self._load()


def screened_policy_controller(
    options: ScreenedPolicyOptions,
    ensemble: EnsembleConfig,
    office: OfficeChoice,
    seed: int,
    checkpoint: str,
    networks: tuple[list[int], str],
) -> DayLoop:
    """The suite's day loop running the screened policy on the office (its tables, evaluations,
    checkpoints). A checkpoint whose networks do not take the office's observation is a
    `rl.policy.PolicyMismatch`."""
    o = options
    schedule = DayLoopSchedule(
        days_per_iteration=o.days_per_iteration, eval_every_days=o.eval_every_days, eval_days=o.eval_days
    )
    kwargs = {"scenario": office.scenario, **office.scenario_overrides}
    env = OfficeEnv(**kwargs)
    spaces = (env.observation_space, env.action_space)
    env.close()
    policy = ScreenedPolicy(options, ensemble, office.office, checkpoint, networks, spaces)
    return DayLoop(policy, kwargs, seed, schedule)
