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
model-predictive planner's does. `best_action` (the evaluation's) is the same choice.

The policy's deterministic action is kept per observation (its float32 bytes) in the policy's
state: on an office whose observation is the day's price alone its tariffs are finite (one fixed
tariff, or the catalogue's profiles), and the first time the network is loaded every catalogue
tariff's action is computed, each as the one-row call a day makes, so the same bits. The network
(RLlib's module, so RLlib itself) is loaded only on an observation not kept: a restored state on
such an office advises without importing RLlib. An office that observes more than prices
(`prev_demand`, `round_day`) keeps nothing: every day is a new observation. The kept actions
are those of the checkpoint as it was read (`checkpoint_identity`): a checkpoint changed since
drops them. The state pickles without the network (the checkpoint is read again when needed, its
sha256 checked for a bundle), so a restored run deploys exactly the days an uninterrupted one would.
"""

from __future__ import annotations

import hashlib
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from rllib_office.control.controller import Deploy
from rllib_office.control.day_loop import DayLoop, DayLoopSchedule
from rllib_office.errors import ConfigError
from rllib_office.planning.day_results import SCREENED_OUT
from rllib_office.planning.ensemble import EnsembleConfig, OnlineEnsemble
from rllib_office.planning.prediction import member_bills
from rllib_office.planning.screen import DEPLOYED_CANDIDATE, ScreenRule
from rllib_office.pretrained.bundle import BUNDLE_FILE, is_bundle
from rllib_office.rl.screened_policy_options import ScreenedPolicyOptions
from rllib_office.sim.baselines import tou_action
from rllib_office.sim.env import OfficeEnv
from rllib_office.sim.office import Office
from rllib_office.sim.scenario import OfficeChoice, Scenario, price_part

# Deploy.role of a day (the module doc)
UNSCREENED, FIRST_DAYS_TOU, POLICY, SCREENED_OUT_ROLE = "unscreened", "first_days_tou", "policy", "screened_out"
UNSCREENED_DAYS = "unscreened_days"  # result key beside the screen's


def checkpoint_identity(checkpoint: str | Path) -> str:
    """What the kept actions were computed from, read without loading it: a bundle's bundle.json
    (it names the weights' sha256, checked on every load), else every file of the algorithm
    checkpoint by relative path, size and modification time."""
    path = Path(checkpoint)
    digest = hashlib.sha256()
    if is_bundle(path):
        digest.update((path / BUNDLE_FILE).read_bytes())
        return digest.hexdigest()
    for root, dirs, files in os.walk(path):
        dirs.sort()
        for name in sorted(files):
            f = Path(root) / name
            st = f.stat()
            digest.update(f"{f.relative_to(path)}\0{st.st_size}\0{st.st_mtime_ns}\n".encode())
    return digest.hexdigest()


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
        field: str = "init_from",
    ) -> None:
        """`checkpoint`: the bundle or algorithm checkpoint (a local path); `networks`: its run's
        hidden sizes and activation; `spaces`: the office's observation and action spaces;
        `field`: what a checkpoint whose networks do not take them is reported against."""
        self.options = options
        self.scenario = scenario
        self.checkpoint = checkpoint
        self.networks = networks
        self.spaces = spaces
        self.field = field
        # the policy's deterministic action per observation (float32 bytes), of the checkpoint
        # `_kept_of` identifies (the module doc); nothing kept where the observation is more than prices
        self._kept: dict[bytes, np.ndarray] = {}
        self._kept_of: str | None = None
        self.online = OnlineEnsemble(ensemble)
        self.screen = ScreenRule(candidates=1, kappa=options.kappa)
        self.days = 0
        self.unscreened = 0
        self.screened_out = 0
        self._open: Deploy | None = None
        self._load()

    def _load(self) -> None:
        self.office = Office(self.scenario)  # bills predicted demand only (Office.outcome), never the workers
        self._module: Any = None  # the network, loaded on the first observation not kept
        self._checked = False  # whether the kept actions were checked against the checkpoint in this process

    @property
    def module(self) -> Any:
        """The policy's RLModule (`rl.policy.trained_policy_module`: RLlib and torch, no Ray)."""
        if self._module is None:
            from rllib_office.rl.policy import PolicyMismatch, trained_policy_module

            hidden, activation = self.networks
            try:
                self._module = trained_policy_module(self.checkpoint, *self.spaces, hidden, activation)
            except PolicyMismatch as exc:
                raise ConfigError(f"{self.field}: {exc}") from None
        return self._module

    @property
    def keeps_actions(self) -> bool:
        """Whether the office's observations are finitely many (the day's price alone)."""
        return tuple(self.scenario.observation) == ("price",)

    # -- the pieces ----------------------------------------------------------------------------
    def _network_action(self, obs: np.ndarray) -> np.ndarray:
        from rllib_office.rl.policy import deterministic_actions

        a = deterministic_actions(self.module, obs)[0]
        return np.clip(np.asarray(a, np.float64), -1.0, 1.0)

    def action(self, obs: np.ndarray) -> np.ndarray:
        """The policy's deterministic action for the day's observation, in the action box: the kept
        one, else the network's (loaded now, and every catalogue tariff's action kept with it)."""
        obs = np.asarray(obs, np.float32)
        if not self.keeps_actions:
            return self._network_action(obs)
        if not self._checked:
            identity = checkpoint_identity(self.checkpoint)
            if identity != self._kept_of:
                self._kept, self._kept_of = {}, identity
            self._checked = True
        a = self._kept.get(obs.tobytes())
        if a is None:
            for row in [obs, *np.asarray(self.scenario.tariff_catalogue, np.float32)]:
                if row.tobytes() not in self._kept:
                    self._kept[row.tobytes()] = self._network_action(row)
            a = self._kept[obs.tobytes()]
        return a.copy()

    def member_bills(self, actions: np.ndarray, tariff: np.ndarray) -> np.ndarray:
        """Each member's predicted bill (K, N) of actions (N, 10) under the day's tariff, in numpy
        (`prediction.StackedMembers`: no torch on an evening that refits nothing)."""
        return member_bills(self.office, self.online.stacked(), actions, tariff)

    def choose(self, obs: np.ndarray) -> Deploy:
        """The policy's action if it passes the screen, else TOU's (before the first fit, the
        policy's action: what the evaluation deploys); changes nothing."""
        tariff = price_part(self.scenario, obs)
        a = self.action(obs)
        if not self.online.fitted:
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
        if not self.online.fitted and self.days % 2:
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
        for attr in ("office", "_module", "_checked"):
            state.pop(attr)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        config, ensemble = state.pop("online")
        self.__dict__.update({"field": "init_from", "_kept": {}, "_kept_of": None, **state})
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
    field: str = "init_from",
) -> DayLoop:
    """The suite's day loop running the screened policy on the office (its tables, evaluations,
    checkpoints). A checkpoint whose networks do not take the office's observation is a
    ConfigError naming `field`, when the network is first loaded (the first day's action)."""
    o = options
    schedule = DayLoopSchedule(
        days_per_iteration=o.days_per_iteration, eval_every_days=o.eval_every_days, eval_days=o.eval_days
    )
    kwargs = {"scenario": office.scenario, **office.scenario_overrides}
    env = OfficeEnv(**kwargs)
    spaces = (env.observation_space, env.action_space)
    env.close()
    policy = ScreenedPolicy(options, ensemble, office.office, checkpoint, networks, spaces, field)
    return DayLoop(policy, kwargs, seed, schedule)
