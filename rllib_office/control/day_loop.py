"""A day-by-day controller's run: its policy's days deployed on the target office, the tables,
the evaluations and the checkpoints (the `Controller` a `DayPolicy` becomes).

Each day the policy sees the office's observation, chooses an action, and is handed the day's
outcome as `OfficeEnv.step` reports it (hence `Office.evaluate`, the one place money is
computed); the day is logged with `control.tables.day_row`, so days.parquet and evals.parquet
have SAC's columns. The evaluation (`control.evaluation`, SAC's rule) deploys the policy's
`best_action` on a private copy of the office. The state (the policy, pickled, the tables and
both offices' day state) is the checkpoint, so a restored run deploys the days an uninterrupted
one would. No Ray or torch is loaded here.
"""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from rllib_office.control.controller import DayPolicy
from rllib_office.control.evaluation import Evaluator
from rllib_office.control.tables import (
    DAY_COLUMNS,
    DEPLOYED_COST,
    EVAL_COST,
    PLANNING_DAYS,
    REAL_DAYS,
    SIMULATED_DAYS,
    RowLog,
    day_row,
    write_tables,
)
from rllib_office.sim.env import OfficeEnv

STATE_FILE = "controller_state.pkl"  # the policy, the tables and the offices' day state
# Where black-box checkpoints kept it before the loop served every day policy: still read.
LEGACY_STATE_FILE = "blackbox_state.pkl"


class DayLoopSchedule(BaseModel):
    """How the loop runs a policy: days per `train()` call, and when its policy is evaluated."""

    model_config = ConfigDict(frozen=True)

    days_per_iteration: int = Field(ge=1)
    eval_every_days: int = Field(ge=1)
    eval_days: int = Field(ge=1)


class DayLoop:
    """Deploys `days_per_iteration` days of `policy` per `train()` call (see the module doc)."""

    def __init__(self, policy: DayPolicy, office: dict[str, Any], seed: int, schedule: DayLoopSchedule) -> None:
        """`office`: OfficeEnv's keyword arguments (the scenario and its overrides); both the
        target office and its private evaluation copy are reset with `seed`."""
        self.policy = policy
        self.schedule = schedule
        self.env = OfficeEnv(**office)  # the target office: every deployed day
        self.eval_env = OfficeEnv(**office)  # its private copy: evaluations, never data
        self.env.reset(seed=seed)
        self.eval_env.reset(seed=seed)
        self.day_log = RowLog(DAY_COLUMNS)
        self.evaluator = Evaluator(schedule.eval_every_days, schedule.eval_days)
        self.iteration = 0

    @property
    def eval_log(self) -> RowLog:
        """The evaluations' table (the evaluator's)."""
        return self.evaluator.log

    def train(self) -> dict[str, Any]:
        """One iteration: deploy its days, hand each outcome to the policy; evaluate when due."""
        costs = [float(self.deploy_day()["cost_usd"]) for _ in range(self.schedule.days_per_iteration)]
        self._maybe_evaluate(len(costs))
        self.iteration += 1
        last_eval = self.eval_log.frame()["cost_usd"].iloc[-1] if len(self.eval_log) else float("nan")
        return {
            REAL_DAYS: len(self.day_log),
            SIMULATED_DAYS: 0,
            DEPLOYED_COST: float(np.mean(costs)),
            EVAL_COST: float(last_eval),
            **self.policy.metrics(),
        }

    def deploy_day(self) -> dict[str, Any]:
        """One real day: the policy's action for the target office's observation, deployed, the
        row logged, the outcome handed back to the policy; the office's info is returned. The
        whole of a day, so whatever drives the loop day by day (the advisor, whose target office
        replays a building's meter log: rllib_office.control.metered_office) runs the very days
        `train` runs."""
        d = self.policy.next_day(self.env.observation())
        _, reward, terminated, truncated, info = self.env.step(np.asarray(d.action, np.float32))
        self.day_log.append(**day_row(len(self.day_log), self.iteration, info, reward))
        self.policy.observe(info)
        if terminated or truncated:
            self.env.reset()
        return info

    def _maybe_evaluate(self, new_days: int) -> None:
        """The policy's best action on the private office each time `eval_every_days` days have
        passed (as SAC). The office goes on from its last evaluation day; each day deploys the
        best action for that day's observation."""
        if not self.evaluator.due(len(self.day_log), new_days):
            return

        def act(obs: np.ndarray) -> np.ndarray:
            return np.asarray(self.policy.best_action(obs), np.float32)

        self.evaluator.evaluate(self.eval_env, act, self.eval_env.observation(), len(self.day_log), self.iteration)

    # -- state -------------------------------------------------------------------------------
    def get_state(self) -> dict[str, Any]:
        return {
            "search": self.policy,  # the key black-box checkpoints have always used
            "days": self.day_log.get_state(),
            "evals": self.eval_log.get_state(),
            "iteration": self.iteration,
            "env": self.env.day_state(),
            "eval_env": self.eval_env.day_state(),
        }

    def set_state(self, state: dict[str, Any]) -> None:
        self.policy = state["search"]
        self.day_log.set_state(state["days"])
        self.eval_log.set_state(state["evals"])
        self.iteration = int(state["iteration"])
        self.env.set_day_state(state["env"])
        self.eval_env.set_day_state(state["eval_env"])

    def save_checkpoint(self, checkpoint_dir: str) -> None:
        """The state (pickled), and the tables and counts as SAC's checkpoints carry them."""
        path = Path(checkpoint_dir)
        with (path / STATE_FILE).open("wb") as f:
            pickle.dump(self.get_state(), f)
        counts = {REAL_DAYS: len(self.day_log), SIMULATED_DAYS: 0, PLANNING_DAYS: 0, "iteration": self.iteration}
        write_tables(path, self.day_log, self.eval_log, counts)

    def load_checkpoint(self, checkpoint_dir: str) -> None:
        path = Path(checkpoint_dir)
        state_file = path / STATE_FILE if (path / STATE_FILE).exists() else path / LEGACY_STATE_FILE
        with state_file.open("rb") as f:
            self.set_state(pickle.load(f))

    def stop(self) -> None:
        self.env.close()
        self.eval_env.close()
