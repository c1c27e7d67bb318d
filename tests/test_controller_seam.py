"""The controller seam: one registry entry per experiment kind, every built controller a
`Controller`, and the day loop running any `DayPolicy` with the suite's tables and exact resume."""

from __future__ import annotations

import pickle
from collections.abc import Mapping
from pathlib import Path
from typing import Any, get_args

import numpy as np
import pytest

from rllib_office.control.controller import Controller, DayPolicy, Deploy
from rllib_office.control.day_loop import DayLoop, DayLoopSchedule
from rllib_office.control.tables import DAY_COLUMNS, REAL_DAYS
from rllib_office.orchestration.config.experiment import BLACKBOX_KINDS, Kind, load_experiment
from rllib_office.orchestration.training.controllers import CONTROLLERS, build_controller, extra_scores
from rllib_office.orchestration.training.resolve import resolve
from rllib_office.sim.baselines import all_baselines, tou_action
from rllib_office.sim.scenario import load_scenario

EXPERIMENTS = Path(__file__).resolve().parents[1] / "tune_configs" / "experiments"


def test_every_experiment_kind_has_one_registry_entry():
    assert sorted(CONTROLLERS) == sorted(get_args(Kind))


def test_a_kind_without_sac_and_without_a_controller_is_refused_not_served_by_sac(monkeypatch):
    from rllib_office.orchestration.training import controllers

    monkeypatch.setattr(controllers, "NO_SAC_KINDS", (*controllers.NO_SAC_KINDS, "annealing"))
    with pytest.raises(ValueError, match="'annealing'"):
        controllers._entry("annealing")


class _TouWithAWiggle:
    """A day policy outside every package of the suite: TOU's points of the day's tariff, every
    third day moved by a seeded draw; it keeps what it was told (a policy learns only through
    `observe`)."""

    def __init__(self, scenario_name: str, seed: int) -> None:
        self.scenario = load_scenario(scenario_name)
        self.rng = np.random.default_rng(seed)
        self.days = 0
        self.bills: list[float] = []

    def next_day(self, obs: np.ndarray) -> Deploy:
        action = tou_action(self.scenario, np.asarray(obs, float) if self.scenario.tariffs else None)
        if self.days % 3 == 2:
            return Deploy(np.clip(action + self.rng.normal(0, 0.3, action.shape), -1, 1), "wiggle")
        return Deploy(action, "tou")

    def observe(self, outcome: Mapping[str, Any]) -> None:
        self.days += 1
        self.bills.append(float(outcome["cost_usd"]))

    def best_action(self, obs: np.ndarray) -> np.ndarray:
        return tou_action(self.scenario, np.asarray(obs, float) if self.scenario.tariffs else None)

    def metrics(self) -> dict[str, float]:
        return {"told_days": float(self.days)}


SCHEDULE = DayLoopSchedule(days_per_iteration=10, eval_every_days=20, eval_days=1)


@pytest.mark.parametrize("scenario", ["officelearn-2021", "officelearn-2021-noisy", "officelearn-2021-rtp"])
def test_the_day_loop_runs_any_day_policy_with_the_suites_tables_and_resumes_exactly(scenario, tmp_path):
    policy = _TouWithAWiggle(scenario, seed=5)
    assert isinstance(policy, DayPolicy)
    loop = DayLoop(policy, {"scenario": scenario}, seed=3, schedule=SCHEDULE)
    assert isinstance(loop, Controller)
    result = loop.train()
    assert result[REAL_DAYS] == 10 and result["told_days"] == 10.0
    loop.train()
    loop.save_checkpoint(str(tmp_path))
    for _ in range(3):
        loop.train()
    days = loop.day_log.frame()
    assert list(days.columns) == list(DAY_COLUMNS) and days["day"].tolist() == list(range(50))
    assert policy.bills == days["cost_usd"].tolist()  # the policy was told each deployed day's bill
    assert len(loop.eval_log) == 3  # days 0, 20, 40
    if scenario == "officelearn-2021":  # TOU's days cost TOU's, the wiggled ones not
        tou = all_baselines(load_scenario(scenario))["tou"].usd_per_day
        cost = days["cost_usd"].to_numpy()
        assert np.allclose(cost[np.arange(50) % 3 != 2], tou) and not np.allclose(cost[np.arange(50) % 3 == 2], tou)
    # A fresh loop restored from the checkpoint deploys the same last 30 days, bit for bit
    # (the policy's draws and, on the noisy and rtp offices, the office's).
    again = DayLoop(_TouWithAWiggle(scenario, seed=99), {"scenario": scenario}, seed=0, schedule=SCHEDULE)
    again.load_checkpoint(str(tmp_path))
    for _ in range(3):
        again.train()
    resumed = again.day_log.frame()
    assert resumed["cost_usd"].tolist() == days["cost_usd"].tolist()
    assert all(np.array_equal(a, b) for a, b in zip(resumed["points"], days["points"], strict=True))
    assert pickle.loads(pickle.dumps(again.policy)).days == 50


def test_a_black_box_kind_is_built_through_the_registry_as_a_controller():
    run = resolve(load_experiment(EXPERIMENTS / "cmaes_smoke.yaml"))
    controller = build_controller(run)
    try:
        assert isinstance(controller, Controller)
        assert isinstance(controller.search, DayPolicy)
        assert controller.train()[REAL_DAYS] == run.experiment.blackbox.days_per_iteration
    finally:
        controller.stop()
    assert set(BLACKBOX_KINDS) <= set(CONTROLLERS)


def test_sac_is_built_through_the_registry_as_a_controller(ray_session):
    run = resolve(load_experiment(EXPERIMENTS / "online_sac_smoke.yaml"))
    controller = build_controller(run)
    try:
        assert isinstance(controller, Controller)
        assert controller.train()[REAL_DAYS] == run.experiment.online.days_per_iteration
    finally:
        controller.stop()


@pytest.mark.slow
def test_only_dagger_with_random_data_days_has_their_account_among_its_scores():
    dagger = load_experiment(EXPERIMENTS / "dagger_sac_smoke.yaml")
    tou = all_baselines(dagger.office)["tou"].usd_per_day
    account = extra_scores(dagger, dagger.office, tou)["data_days_account"]
    assert account["data_days"] == dagger.planning_model_config().data_days
    for name in ("online_sac_smoke", "two_stage_dagger_sac_smoke", "cmaes_smoke"):
        exp = load_experiment(EXPERIMENTS / f"{name}.yaml")
        assert extra_scores(exp, exp.office, tou) == {}, name
