"""Model-predictive control (rllib_office.planning.model_predictive): its plan is the day's
tariff's, a plan failing the screen against TOU's points of the day is never deployed, it never
calls the simulator's response, it resumes bit for bit (SIGKILL included), and its options are
validated in one line before Ray starts."""

from __future__ import annotations

import json
import os
import pickle
import subprocess
import sys
from pathlib import Path

import numpy as np
import own_session
import pandas as pd
import pytest

from rllib_office.config_files import read_config
from rllib_office.control.controller import Controller, DayPolicy
from rllib_office.control.tables import DAY_COLUMNS, REAL_DAYS
from rllib_office.errors import ConfigError
from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.orchestration.training.controllers import build_controller
from rllib_office.orchestration.training.resolve import resolve
from rllib_office.planning import model_predictive as mp
from rllib_office.planning.model_predictive import ModelPredictivePolicy, model_predictive_controller
from rllib_office.planning.screen import ScreenRule
from rllib_office.sim.baselines import tou_action
from rllib_office.sim.office import Office
from rllib_office.sim.scenario import HOURS

EXPERIMENTS = Path(__file__).resolve().parents[1] / "tune_configs" / "experiments"
SMOKE = EXPERIMENTS / "model_predictive_smoke.yaml"


def _controller(overrides: dict | None = None):
    exp = load_experiment(SMOKE, overrides or {})
    return exp, model_predictive_controller(exp.model_predictive, exp.model_predictive_ensemble(), exp, exp.seed)


def _run(overrides: dict | None = None, iterations: int | None = None) -> pd.DataFrame:
    exp, c = _controller(overrides)
    m = exp.model_predictive
    for _ in range(iterations or m.real_days // m.days_per_iteration):
        c.train()
    return c.day_log.frame()


def _same(a: pd.DataFrame, b: pd.DataFrame) -> bool:
    return a["cost_usd"].tolist() == b["cost_usd"].tolist() and all(
        np.array_equal(x, y) for x, y in zip(a["points"], b["points"], strict=True)
    )


def test_the_kind_is_built_through_the_registry_as_a_controller():
    run = resolve(load_experiment(SMOKE))
    controller = build_controller(run)
    try:
        assert isinstance(controller, Controller) and isinstance(controller.policy, DayPolicy)
        result = controller.train()
        assert result[REAL_DAYS] == run.experiment.model_predictive.days_per_iteration
        assert {mp.FITS, mp.PLAN_MS_MEAN, mp.SCREENED_OUT, mp.TRACKED_ERROR} <= set(result)
    finally:
        controller.stop()


def _fitted_policy(scenario: str = "officelearn-2021", overrides: dict | None = None) -> ModelPredictivePolicy:
    """A policy whose ensemble is fit on 20 random days of the office (computed here, by the test)."""
    exp, c = _controller({"scenario": scenario, **(overrides or {})})
    policy = c.policy
    office = Office(exp.office)
    rng = np.random.default_rng(5)
    points = office.points_from_action(rng.uniform(-1, 1, (20, HOURS)))
    profiles = rng.integers(len(exp.office.tariff_catalogue), size=20)
    policy.online.add(points, office.mean_demand(points), profiles)
    assert policy.online.ensemble is not None
    return policy


def test_a_state_restores_and_predicts_without_torch_models_and_from_a_torch_state():
    """The ensemble's state keeps numpy weights; restored, it predicts through
    `prediction.StackedMembers` without building torch models, exactly as before the save, and a
    state saved with torch tensors as weights (as before the numpy states) restores to the same."""
    import torch

    from rllib_office.planning.ensemble import OnlineEnsemble

    policy = _fitted_policy()
    points = policy.office.points_from_action(np.random.default_rng(1).uniform(-1, 1, (30, HOURS)))
    expected = policy.predict_all(points)
    state = policy.online.get_state()
    assert all(isinstance(v, np.ndarray) for m in state["ensemble"] for v in m["weights"].values())
    as_torch = {**state, "ensemble": [{**m, "weights": {k: torch.as_tensor(v) for k, v in m["weights"].items()}}
                                      for m in state["ensemble"]]}  # fmt: skip
    for saved in (state, as_torch):
        online = OnlineEnsemble(policy.online.config)
        online.set_state(saved)
        assert np.array_equal(online.stacked().predict_all(points), expected)
        assert online._models is None  # no torch model was built to predict
        np.testing.assert_allclose(online.ensemble.predict_all(points), expected, atol=1e-3)


# Two tariffs whose peaks are in different hours: their plans should shift demand differently.
LATE_PEAK = np.array([0.103] * 5 + [0.4] * 3 + [0.103] * 2)
EARLY_PEAK = np.array([0.4] * 3 + [0.103] * 7)


def _mean_bill(policy: ModelPredictivePolicy, action: np.ndarray, tariff: np.ndarray) -> float:
    return float(policy.member_bills(action[None, :], tariff).mean())


def test_the_plan_is_the_days_tariffs():
    """The same policy and seed, two tariffs: two plans, each predicted cheaper under its own
    tariff than the other's plan; and through the seam, the observation's tariff is planned for."""
    policy = _fitted_policy()
    # The planner's batched members are the ensemble's members (float64 against torch's float32).
    points = policy.office.points_from_action(np.random.default_rng(0).uniform(-1, 1, (50, HOURS)))
    np.testing.assert_allclose(policy.predict_all(points), policy.online.ensemble.predict_all(points), atol=1e-3)
    start = np.zeros(HOURS)
    late = policy.plan(LATE_PEAK, "mean", None, 3, start)
    early = policy.plan(EARLY_PEAK, "mean", None, 3, start)
    assert np.abs(late - early).max() > 0.05
    assert _mean_bill(policy, late, LATE_PEAK) < _mean_bill(policy, early, LATE_PEAK)
    assert _mean_bill(policy, early, EARLY_PEAK) < _mean_bill(policy, late, EARLY_PEAK)
    # The seam: two copies in one state, shown two tariffs, deploy two different days, each the
    # plan (or TOU's points) of its own tariff.
    a, b = pickle.loads(pickle.dumps(policy)), pickle.loads(pickle.dumps(policy))
    da, db = a.next_day(LATE_PEAK.astype(np.float32)), b.next_day(EARLY_PEAK.astype(np.float32))
    assert np.abs(da.action - db.action).max() > 0.05
    for d, g in ((da, LATE_PEAK), (db, EARLY_PEAK)):
        tou = tou_action(policy.scenario, g)
        assert np.array_equal(d.action, tou) or a.bound(d.action, g) <= 0


class _Checked:
    """A policy seen from outside: every deployed day's bound recomputed from its ensemble."""

    def __init__(self, policy: ModelPredictivePolicy, env, kappa: float) -> None:
        self.policy, self.env, self.rule = policy, env, ScreenRule(1, kappa)
        self.plans = self.tou_days = 0

    def next_day(self, obs):
        d = self.policy.next_day(obs)
        g = self.env.day_tariff()
        g = self.env.scenario.tariff if g is None else g
        np.testing.assert_array_equal(mp.price_part(self.env.scenario, obs), g)  # the exact tariff of the day
        tou = tou_action(self.env.scenario, g)
        if self.policy.online.ensemble is not None:
            bills = self.policy.member_bills(np.stack([d.action, tou]), g)  # TOU of THIS day's tariff
            if np.array_equal(d.action, tou):
                self.tou_days += 1
            else:
                assert self.rule.bounds(bills[:, :1], bills[:, 1])[0] <= 0, "a plan failing the screen was deployed"
                self.plans += 1
        return d

    def __getattr__(self, name):
        return getattr(self.policy, name)


@pytest.mark.parametrize("scenario", ["officelearn-2021", "officelearn-2021-rtp"])
def test_a_plan_failing_the_screen_is_never_deployed(scenario):
    """End to end on the loop: each deployed day after the first fit is TOU's points of the day's
    tariff or a plan whose bound against them passes; with an impossible kappa, only TOU's."""
    kappa = 1.0  # with plans over the whole box: some pass, some fail (21 / 9 and 27 / 3 days here)
    over = {"kappa": kappa, "real_days": 40, "trust_radius": None}
    exp, c = _controller({"scenario": scenario, "model_predictive": over})
    c.policy = checked = _Checked(c.policy, c.env, kappa)
    for _ in range(8):
        c.train()
    assert checked.plans > 0 and checked.policy.screened_out > 0  # both happened
    assert checked.tou_days == checked.policy.screened_out
    exp, c = _controller({"scenario": scenario, "model_predictive": {"kappa": 1e9}})
    c.policy = checked = _Checked(c.policy, c.env, 1e9)
    for _ in range(6):
        c.train()
    assert checked.plans == 0 and checked.tou_days == 20


def test_the_policy_never_calls_the_simulators_response(monkeypatch):
    """While the policy runs (next_day, observe, best_action, metrics), any call of the workers'
    response, of the oracle or of a baseline search raises; the office's own days still call it."""
    _, c = _controller({"model_predictive": {"real_days": 40}})
    c.policy, calls = own_session.guard_simulator(monkeypatch, c.policy)
    for _ in range(8):
        c.train()
    assert calls["office"] >= 40  # the guard is on the path the office's days take
    assert c.policy.policy.online.fits >= 3 and c.policy.policy.planned > 0 and len(c.eval_log) > 0


@pytest.mark.slow
def test_restored_state_continues_bit_for_bit(tmp_path):
    """Checkpoint mid-run (ensemble, generators, tables, offices), restore into a new controller:
    the same days follow as in the uninterrupted run, on a real-time-price office too."""
    for scenario in ("officelearn-2021", "officelearn-2021-rtp"):
        over = {"scenario": scenario}
        whole = _run(over)
        _, first = _controller(over)
        for _ in range(3):
            first.train()
        ckpt = tmp_path / scenario
        ckpt.mkdir()
        first.save_checkpoint(str(ckpt))
        _, second = _controller(over)
        second.load_checkpoint(str(ckpt))
        for _ in range(5):
            second.train()
        assert _same(second.day_log.frame(), whole)
    other = _run({"seed": 1}, iterations=4)
    assert not _same(whole.iloc[: len(other)], other)


@pytest.mark.slow
def test_resume_after_kill_gives_the_uninterrupted_days(tmp_path):
    """`rllib-office train` killed (SIGKILL) and run again: the days are those of one unbroken run."""
    run = tmp_path / "run"
    days = 100
    sets = {
        "model_predictive.real_days": days,
        "model_predictive.days_per_iteration": 1,
        "model_predictive.checkpoint_every_iterations": 5,
    }
    cmd = [sys.executable, "-m", "rllib_office.cli", "train", str(SMOKE), "--out", str(run), "--num-cpus", "1"]
    cmd += [a for k, v in sets.items() for a in ("--set", f"{k}={v}")]
    env = {**os.environ, "RAY_ADDRESS": "", "TUNE_GLOBAL_CHECKPOINT_S": "1"}
    every = sets["model_predictive.checkpoint_every_iterations"]
    own_session.kill_once_restorable(cmd, env, run, checkpoint_every=every)
    assert not (run / "summary.json").exists()
    second = own_session.run(cmd, env, timeout=600)
    assert second.returncode == 0, second.stderr[-2000:]
    results = [json.loads(line) for f in run.glob("tune/*/*/result.json") for line in f.read_text().splitlines()]
    assert any(r["iterations_since_restore"] < r["training_iteration"] for r in results), "restarted from day 0"
    assert all("plan_ms_mean" in r for r in results)
    got = pd.read_parquet(run / "days.parquet")
    assert tuple(got.columns) == DAY_COLUMNS
    whole = _run({"model_predictive": {"real_days": days, "days_per_iteration": 1}})
    assert got["day"].tolist() == list(range(days)) and _same(got, whole)
    summary = json.loads((run / "summary.json").read_text())
    assert summary["kind"] == "model_predictive" and summary["real_days"] == days


@pytest.mark.parametrize(
    "overrides, field",
    [
        ({"model_predictive": {"members": 0}}, "model_predictive.members"),
        ({"model_predictive": {"kappa": -0.1}}, "model_predictive.kappa"),
        ({"model_predictive": {"exploration": "ucb"}}, "model_predictive.exploration"),
        ({"model_predictive": {"optimism_beta": -1}}, "model_predictive.optimism_beta"),
        ({"model_predictive": {"cma_popsize": 1}}, "model_predictive.cma_popsize"),
        ({"model_predictive": {"trust_radius": 0}}, "model_predictive.trust_radius"),
        ({"model_predictive": {"first_fit_days": 1}}, "model_predictive.first_fit_days"),
        ({"model_predictive": {"real_days": 42}}, "multiple of"),
        ({"model_predictive": {"kapa": 1}}, "model_predictive.kapa: unknown field; did you mean 'kappa'?"),
        ({"model_predictive": {"model_overrides": {"hidden": 0}}}, "hidden"),
        ({"scenario": "officelearn-2021-rtp", "scenario_overrides": {"observation": ["prev_demand"]}}, "add `price`"),
        ({"sac": read_config(EXPERIMENTS / "sac_protocol.yaml")["sac"]}, "takes no `sac`"),
    ],
)
def test_bad_options_fail_in_one_line(overrides, field):
    with pytest.raises(ConfigError) as exc:
        load_experiment(SMOKE, overrides)
    assert field in str(exc.value) and "\n" not in str(exc.value)


def test_bad_option_on_the_command_line_exits_2_before_ray(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "rllib_office.cli", "train", str(SMOKE), "--out", str(tmp_path / "r"),
         "--set", "model_predictive.members=0"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert out.returncode == 2 and "model_predictive.members" in out.stderr and out.stderr.strip().count("\n") == 0
    assert not (tmp_path / "r").exists()
