"""Composite Bayesian optimization (rllib_office.planning.composite_bo): its objective is the
office's bill of the modelled demand to the cent, its plan is the day's tariff's, a plan failing
the screen against TOU's points of the day is never deployed, it never calls the simulator's
response, it resumes bit for bit (SIGKILL included), and its options are validated in one line
before Ray starts."""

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
import torch

from rllib_office.config_files import read_config
from rllib_office.control.controller import Controller, DayPolicy
from rllib_office.control.tables import DAY_COLUMNS, REAL_DAYS
from rllib_office.errors import ConfigError
from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.orchestration.training.controllers import build_controller
from rllib_office.orchestration.training.resolve import resolve
from rllib_office.planning import composite_bo as cbo
from rllib_office.planning import model_predictive as mp
from rllib_office.planning.composite_bo import CompositeBOPolicy, composite_bo_controller
from rllib_office.planning.screen import ScreenRule
from rllib_office.sim.baselines import tou_action
from rllib_office.sim.office import Office
from rllib_office.sim.scenario import HOURS, load_scenario

EXPERIMENTS = Path(__file__).resolve().parents[1] / "tune_configs" / "experiments"
SMOKE = EXPERIMENTS / "composite_bo_smoke.yaml"


def _controller(overrides: dict | None = None):
    exp = load_experiment(SMOKE, overrides or {})
    return exp, composite_bo_controller(exp.composite_bo, exp, exp.seed)


def _run(overrides: dict | None = None, iterations: int | None = None) -> pd.DataFrame:
    exp, c = _controller(overrides)
    o = exp.composite_bo
    for _ in range(iterations or o.real_days // o.days_per_iteration):
        c.train()
    return c.day_log.frame()


def _same(a: pd.DataFrame, b: pd.DataFrame) -> bool:
    return a["cost_usd"].tolist() == b["cost_usd"].tolist() and all(
        np.array_equal(x, y) for x, y in zip(a["points"], b["points"], strict=True)
    )


@pytest.mark.parametrize("scenario", ["officelearn-2021", "officelearn-2021-rtp", "mixed-office"])
def test_the_objective_is_the_offices_bill_to_the_cent(scenario):
    """GenericMCObjective of sampled demand = minus Office.outcome's bill of the same demand,
    under each of the office's tariffs and an arbitrary one."""
    s = load_scenario(scenario)
    office = Office(s)
    rng = np.random.default_rng(0)
    demand = rng.uniform(0, 250, (7, 3, HOURS))  # (samples, q, hours): as BoTorch hands it
    for g in [*s.tariff_catalogue, rng.uniform(0.05, 0.6, HOURS)]:
        got = -cbo.bill_objective(cbo.hourly_prices(office, g))(torch.as_tensor(demand)).numpy()
        flat = demand.reshape(-1, HOURS)
        want = office.outcome(np.zeros_like(flat), flat, g).cost_usd.reshape(7, 3)
        assert got.shape == want.shape
        np.testing.assert_array_equal(np.round(got, 2), np.round(want, 2))
        np.testing.assert_allclose(got, want, rtol=1e-12)


@pytest.mark.slow
def test_the_kind_is_built_through_the_registry_as_a_controller():
    run = resolve(load_experiment(SMOKE))
    controller = build_controller(run)
    try:
        assert isinstance(controller, Controller) and isinstance(controller.policy, DayPolicy)
        result = controller.train()
        assert result[REAL_DAYS] == run.experiment.composite_bo.days_per_iteration
        assert {cbo.GP_FITS, cbo.PLAN_MS_MEAN, cbo.SCREENED_OUT, cbo.PLANNED} <= set(result)
    finally:
        controller.stop()


def _fitted_policy(scenario: str = "officelearn-2021", overrides: dict | None = None) -> CompositeBOPolicy:
    """A policy whose GP holds 20 random days of the office (computed here, by the test)."""
    exp, c = _controller({"scenario": scenario, **(overrides or {})})
    policy = c.policy
    office = Office(exp.office)
    points = office.points_from_action(np.random.default_rng(5).uniform(-1, 1, (20, HOURS)))
    policy.x, policy.y = points / exp.office.points_max, office.mean_demand(points)
    assert policy.model() is not None
    return policy


# Two tariffs whose peaks are in different hours: their plans should shift demand differently
# (float32-exact: the observation shows the tariff in float32).
LATE_PEAK = np.array([0.103] * 5 + [0.4] * 3 + [0.103] * 2, np.float32).astype(np.float64)
EARLY_PEAK = np.array([0.4] * 3 + [0.103] * 7, np.float32).astype(np.float64)


@pytest.mark.slow
def test_the_plan_is_the_days_tariffs():
    """The same GP and seed, two tariffs: two plans, each with a lower mean bill under its own
    tariff than the other's plan; and through the seam, the observation's tariff is planned for."""
    policy = _fitted_policy(overrides={"composite_bo": {"trust_radius": None}})
    late = policy.plan(LATE_PEAK, "qsimple_regret", 3)
    early = policy.plan(EARLY_PEAK, "qsimple_regret", 3)
    assert np.abs(late - early).max() > 0.05
    bills = lambda g: policy.mean_bills(np.stack([late, early]), g)  # noqa: E731
    assert bills(LATE_PEAK)[0] < bills(LATE_PEAK)[1] and bills(EARLY_PEAK)[1] < bills(EARLY_PEAK)[0]
    a, b = pickle.loads(pickle.dumps(policy)), pickle.loads(pickle.dumps(policy))
    da, db = a.next_day(LATE_PEAK.astype(np.float32)), b.next_day(EARLY_PEAK.astype(np.float32))
    assert np.abs(da.action - db.action).max() > 0.05
    for d, shown, p in ((da, LATE_PEAK, a), (db, EARLY_PEAK, b)):
        g = mp.price_part(policy.scenario, shown.astype(np.float32))  # the tariff the policy read
        assert np.array_equal(d.action, tou_action(policy.scenario, g)) or p.bound(d.action, g) <= 0


class _Checked:
    """A policy seen from outside: every deployed day's bound recomputed from its GP's draws."""

    def __init__(self, policy: CompositeBOPolicy, env, kappa: float) -> None:
        self.policy, self.env, self.rule = policy, env, ScreenRule(1, kappa)
        self.plans = self.tou_days = 0

    def next_day(self, obs):
        d = self.policy.next_day(obs)
        g = self.env.day_tariff()
        g = self.env.scenario.tariff if g is None else g
        np.testing.assert_array_equal(mp.price_part(self.env.scenario, obs), g)  # the exact tariff of the day
        tou = tou_action(self.env.scenario, g)
        if d.role != "explore":
            bills = self.policy.screen_bills(np.stack([d.action, tou]), g)  # TOU of THIS day's tariff
            if np.array_equal(d.action, tou):
                self.tou_days += 1
            else:
                assert self.rule.bounds(bills[:, :1], bills[:, 1])[0] <= 0, "a plan failing the screen was deployed"
                self.plans += 1
        return d

    def __getattr__(self, name):
        return getattr(self.policy, name)


@pytest.mark.slow
@pytest.mark.parametrize("scenario", ["officelearn-2021", "officelearn-2021-rtp"])
def test_a_plan_failing_the_screen_is_never_deployed(scenario):
    """End to end on the loop: each planned day is TOU's points of the day's tariff or a plan
    whose bound against them passes (both happen); with an impossible kappa, only TOU's."""
    over = {"kappa": 0.5, "trust_radius": None, "acquisition": "qucb", "ucb_beta": 4.0}
    _, c = _controller({"scenario": scenario, "composite_bo": over})
    c.policy = checked = _Checked(c.policy, c.env, over["kappa"])
    for _ in range(3):  # 15 days: plans 6 and 10, screened-out days 6 and 2 (fixed and real-time price)
        c.train()
    assert checked.plans > 0 and checked.policy.screened_out > 0  # both happened
    assert checked.tou_days == checked.policy.screened_out
    _, c = _controller({"scenario": scenario, "composite_bo": {"kappa": 1e9, "real_days": 10}})
    c.policy = checked = _Checked(c.policy, c.env, 1e9)
    for _ in range(2):
        c.train()
    assert checked.plans == 0 and checked.tou_days == 10 - c.policy.options.first_fit_days


@pytest.mark.slow
def test_the_policy_never_calls_the_simulators_response(monkeypatch):
    """While the policy runs (next_day, observe, best_action, metrics), any call of the workers'
    response, of the oracle or of a baseline search raises; the office's own days still call it."""
    _, c = _controller({"composite_bo": {"real_days": 10}})
    c.policy, calls = own_session.guard_simulator(monkeypatch, c.policy)
    for _ in range(2):
        c.train()
    assert calls["office"] >= 10  # the guard is on the path the office's days take
    assert c.policy.policy.fits >= 2 and c.policy.policy.planned > 0 and len(c.eval_log) > 0


@pytest.mark.slow
def test_restored_state_continues_bit_for_bit(tmp_path):
    """Checkpoint mid-run (data, hyperparameters, generators, tables, offices), restore into a
    new controller: the same days follow as in the uninterrupted run, on a real-time-price office too."""
    small = {"days_per_iteration": 4, "mc_samples": 8, "raw_samples": 32}  # a smaller search than the smoke's
    for scenario in ("officelearn-2021", "officelearn-2021-rtp"):
        # 8 days: the first GP at day 3, planned days on both sides of the checkpoint at day 4
        over = {"scenario": scenario, "composite_bo": {"real_days": 8, **small}}
        whole = _run(over)
        _, first = _controller(over)
        first.train()
        ckpt = tmp_path / scenario
        ckpt.mkdir()
        first.save_checkpoint(str(ckpt))
        _, second = _controller(over)
        second.load_checkpoint(str(ckpt))
        second.train()
        assert _same(second.day_log.frame(), whole)
    other = _run({"seed": 1, "composite_bo": {"real_days": 8, **small}}, iterations=1)
    assert not _same(whole.iloc[: len(other)], other)


@pytest.mark.slow
def test_resume_after_kill_gives_the_uninterrupted_days(tmp_path):
    """`rllib-office train` killed (SIGKILL) and run again: the days are those of one unbroken run."""
    run = tmp_path / "run"
    # 14 days, a checkpoint every 4: killed once the saved state has seen day 8's result, so it
    # resumes from day 4 or 8, after the first fit (day 3), with a fit still to come (days 6 and 12:
    # refit_growth 2; a fit is most of a day's time). A smaller acquisition search than the smoke's.
    days = 14
    budget = {"mc_samples": 8, "raw_samples": 32, "refit_growth": 2.0}
    sets = {
        "composite_bo.real_days": days,
        "composite_bo.days_per_iteration": 1,
        "composite_bo.checkpoint_every_iterations": 4,
        **{f"composite_bo.{k}": v for k, v in budget.items()},
    }
    cmd = [sys.executable, "-m", "rllib_office.cli", "train", str(SMOKE), "--out", str(run), "--num-cpus", "1"]
    cmd += [a for k, v in sets.items() for a in ("--set", f"{k}={v}")]
    env = {**os.environ, "RAY_ADDRESS": "", "TUNE_GLOBAL_CHECKPOINT_S": "1"}
    every = sets["composite_bo.checkpoint_every_iterations"]
    own_session.kill_once_restorable(cmd, env, run, checkpoint_every=every, timeout=400)
    assert not (run / "summary.json").exists()
    second = own_session.run(cmd, env, timeout=900)
    assert second.returncode == 0, second.stderr[-2000:]
    results = [json.loads(line) for f in run.glob("tune/*/*/result.json") for line in f.read_text().splitlines()]
    assert any(r["iterations_since_restore"] < r["training_iteration"] for r in results), "restarted from day 0"
    assert all("plan_ms_mean" in r for r in results)
    got = pd.read_parquet(run / "days.parquet")
    assert tuple(got.columns) == DAY_COLUMNS
    whole = _run({"composite_bo": {"real_days": days, "days_per_iteration": 1, **budget}})
    assert got["day"].tolist() == list(range(days)) and _same(got, whole)
    summary = json.loads((run / "summary.json").read_text())
    assert summary["kind"] == "composite_bo" and summary["real_days"] == days


@pytest.mark.parametrize(
    "overrides, field",
    [
        ({"composite_bo": {"members": 0}}, "composite_bo.members"),
        ({"composite_bo": {"kappa": -0.1}}, "composite_bo.kappa"),
        ({"composite_bo": {"acquisition": "ei"}}, "composite_bo.acquisition"),
        ({"composite_bo": {"ucb_beta": -1}}, "composite_bo.ucb_beta"),
        ({"composite_bo": {"refit_growth": 1}}, "composite_bo.refit_growth"),
        ({"composite_bo": {"trust_radius": 0}}, "composite_bo.trust_radius"),
        ({"composite_bo": {"first_fit_days": 1}}, "composite_bo.first_fit_days"),
        ({"composite_bo": {"raw_samples": 1}}, "at least num_restarts"),
        ({"composite_bo": {"real_days": 42}}, "multiple of"),
        ({"composite_bo": {"kapa": 1}}, "composite_bo.kapa: unknown field; did you mean 'kappa'?"),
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
         "--set", "composite_bo.kappa=-1"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert out.returncode == 2 and "composite_bo.kappa" in out.stderr and out.stderr.strip().count("\n") == 0
    assert not (tmp_path / "r").exists()
