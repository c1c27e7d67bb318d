"""A black-box controller's run: real days deployed on the target office, tables, checkpoints.

`BlackBoxController` has the part of an RLlib Algorithm the suite uses (`train`,
`save_checkpoint`, `load_checkpoint`, `stop`), so the suite's Tune trial
(orchestration/training/trial.py) holds it as it holds SAC, in `train` and in sweeps alike.
Each day is billed by `OfficeEnv.step` (hence `Office.evaluate`, the one place money is
computed) and logged with `rllib_office.control.tables.day_row`, so days.parquet and
evals.parquet have SAC's columns; the evaluation (`rllib_office.control.evaluation`, SAC's rule)
deploys the incumbent on a private copy of the office. No Ray or torch is loaded here.
"""

from __future__ import annotations

import pickle
from pathlib import Path
from typing import Any

import numpy as np

from rllib_office.blackbox.options import BlackBoxRun
from rllib_office.blackbox.search import day_search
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

STATE_FILE = "blackbox_state.pkl"  # the search, the tables and the offices' episode state
INCUMBENT_COST = "incumbent_cost_usd_per_day"  # the incumbent's mean bill (result key)


class BlackBoxController:
    """Deploys `blackbox.days_per_iteration` days per `train()` call (see the module docstring)."""

    def __init__(self, exp: BlackBoxRun) -> None:
        self.exp = exp
        env_config = {"scenario": exp.scenario, **exp.scenario_overrides}
        self.env = OfficeEnv(**env_config)  # the target office: every deployed day
        self.eval_env = OfficeEnv(**env_config)  # its private copy: evaluations, never data
        self.env.reset(seed=exp.seed)
        self.eval_env.reset(seed=exp.seed)
        self.search = day_search(exp)  # one search, or one per observed price profile (blackbox.context)
        self.day_log = RowLog(DAY_COLUMNS)
        self.evaluator = Evaluator(exp.blackbox.eval_every_days, exp.blackbox.eval_days)
        self.iteration = 0

    @property
    def eval_log(self) -> RowLog:
        """The evaluations' table (the evaluator's)."""
        return self.evaluator.log

    def train(self) -> dict[str, Any]:
        """One iteration: deploy, bill and tell its days; evaluate when due; the result."""
        costs = []
        for _ in range(self.exp.blackbox.days_per_iteration):
            d = self.search.next_day(self.env.observation())
            _, reward, terminated, truncated, info = self.env.step(d.action.astype(np.float32))
            self.day_log.append(**day_row(len(self.day_log), self.iteration, info, reward))
            self.search.billed(float(info["cost_usd"]))
            costs.append(float(info["cost_usd"]))
            if terminated or truncated:
                self.env.reset()
        self._maybe_evaluate(len(costs))
        self.iteration += 1
        last_eval = self.eval_log.frame()["cost_usd"].iloc[-1] if len(self.eval_log) else float("nan")
        return {
            REAL_DAYS: len(self.day_log),
            SIMULATED_DAYS: 0,
            DEPLOYED_COST: float(np.mean(costs)),
            EVAL_COST: float(last_eval),
            INCUMBENT_COST: self.search.incumbent_cost(),
        }

    def _maybe_evaluate(self, new_days: int) -> None:
        """The incumbent on the private office each time `eval_every_days` days have passed (as
        SAC). The office goes on from its last evaluation day; each day deploys the incumbent of
        that day's observation (one incumbent for all days unless blackbox.context)."""
        if not self.evaluator.due(len(self.day_log), new_days):
            return

        def act(obs: np.ndarray) -> np.ndarray:
            return self.search.best_action(obs).astype(np.float32)

        self.evaluator.evaluate(self.eval_env, act, self.eval_env.observation(), len(self.day_log), self.iteration)

    # -- state -------------------------------------------------------------------------------
    def get_state(self) -> dict[str, Any]:
        return {
            "search": self.search,
            "days": self.day_log.get_state(),
            "evals": self.eval_log.get_state(),
            "iteration": self.iteration,
            "env": self.env.day_state(),
            "eval_env": self.eval_env.day_state(),
        }

    def set_state(self, state: dict[str, Any]) -> None:
        self.search = state["search"]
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
        with (Path(checkpoint_dir) / STATE_FILE).open("rb") as f:
            self.set_state(pickle.load(f))

    def stop(self) -> None:
        self.env.close()
        self.eval_env.close()
