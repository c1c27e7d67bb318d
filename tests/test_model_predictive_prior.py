"""Model-predictive control with a prior (model_predictive.prior, plan_from: best_billed,
trust_growth): the prior's table is the pretrained policy's deterministic action, the first day
deploys it, a screened-out day deploys the least-billed day's points only where the screen
says they beat TOU's, the trust radius grows while no bill beats the anchor's, and the options
are validated in one line."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import own_session
import pytest

from rllib_office.errors import ConfigError
from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.planning import model_predictive as mp
from rllib_office.planning.model_predictive import model_predictive_controller
from rllib_office.planning.screen import ScreenRule
from rllib_office.pretrained import shipped_pretraining
from rllib_office.sim.baselines import tou_action
from rllib_office.sim.kpi import annual_cost_usd
from rllib_office.sim.office import Office
from rllib_office.sim.scenario import HOURS, load_scenario

EXPERIMENTS = Path(__file__).resolve().parents[1] / "tune_configs" / "experiments"
PRIOR_SMOKE = EXPERIMENTS / "model_predictive_prior_smoke.yaml"
BUNDLE = shipped_pretraining("pretrain_sac")


def _controller(overrides: dict | None = None):
    """The prior smoke experiment's loop, its prior table computed as the registry computes it."""
    from rllib_office.rl.prior import prior_actions

    exp = load_experiment(PRIOR_SMOKE, overrides or {})
    m = exp.model_predictive
    prior = None if m.prior is None else prior_actions(m.prior, exp.office)
    return exp, model_predictive_controller(m, exp.model_predictive_ensemble(), exp, exp.seed, prior)


def test_the_prior_is_the_bundles_deterministic_action():
    """On officelearn-2021 the table's action bills what the bundle's own evaluation (RLlib's env
    runners, at pretraining) recorded, below TOU; on the rtp office one distinct row per tariff."""
    from rllib_office.rl.prior import prior_actions

    evaluation = json.loads((BUNDLE / "bundle.json").read_text())["evaluation"]
    scenario = load_scenario("officelearn-2021")
    table = prior_actions(BUNDLE, scenario)
    office = Office(scenario)
    usd = float(office.cost_per_day(office.points_from_action(table))[0])
    assert annual_cost_usd(usd, scenario, True) == pytest.approx(evaluation["eval_final_usd_per_year"], abs=0.01)
    assert evaluation["eval_final_usd_per_year"] < evaluation["tou_usd_per_year"]
    assert table.shape == (1, HOURS) and np.abs(table).max() <= 1.0
    rtp = prior_actions(BUNDLE, load_scenario("officelearn-2021-rtp"))
    assert rtp.shape == (20, HOURS) and len(np.unique(rtp.round(6), axis=0)) == 20


class _Roles:
    """The policy seen from outside: each day's role, action and the anchor it had then, and
    every deployed day after the first fit checked against the screen it claims to pass."""

    def __init__(self, policy, env, kappa: float) -> None:
        self.policy, self.env, self.rule = policy, env, ScreenRule(1, kappa)
        self.days: list[tuple[str, np.ndarray, float]] = []  # role, action, bill
        self._pending: tuple[str, np.ndarray] | None = None

    def next_day(self, obs):
        g = self.env.day_tariff()
        g = self.env.scenario.tariff if g is None else g
        billed = [(c, a) for _, a, c in self.days]
        d = self.policy.next_day(obs)
        if not self.days:
            assert d.role == "prior" and np.array_equal(d.action, self.policy.prior_action(g)), "day 1 is not the prior"
        if d.role == "anchor":  # the least-billed deployed day so far, as the office billed it
            least = min(billed, key=lambda ca: ca[0])[1]
            assert np.array_equal(d.action, least), "the fallback is not the least-billed day"
        if self.policy.online.ensemble is not None and d.role != "tou":
            bills = self.policy.member_bills(np.stack([d.action, tou_action(self.env.scenario, g)]), g)
            assert self.rule.bounds(bills[:, :1], bills[:, 1])[0] <= 0, "a day failing the screen was deployed"
        self._pending = (d.role, d.action.copy())
        return d

    def observe(self, outcome):
        role, action = self._pending
        self.days.append((role, action, float(outcome["cost_usd"])))
        return self.policy.observe(outcome)

    def __getattr__(self, name):
        return getattr(self.policy, name)


def test_with_a_prior_day_one_is_its_action_and_a_screened_out_day_the_anchor():
    """End to end on the loop: day 1 deploys the prior's action; with every plan failing the
    screen (its bound made infinite), each day after the first fit deploys the least-billed day's
    points where the screen says they beat TOU's, else TOU's; and with the screen as it is, every
    deployed day after the first fit passes it against TOU's points of the day."""
    kappa = 1.0  # the anchor passes on some days and fails on others (20 / 10 here)
    exp, c = _controller({"model_predictive": {"real_days": 40, "kappa": kappa}})
    c.policy.bound = lambda action, tariff: math.inf  # no plan passes
    c.policy = roles = _Roles(c.policy, c.env, kappa)
    for _ in range(8):
        c.train()
    seen = [r for r, _, _ in roles.days]
    fit = exp.model_predictive.first_fit_days
    assert seen[0] == "prior" and set(seen[1:fit]) == {"explore"}
    assert set(seen[fit:]) == {"anchor", "tou"}, seen
    exp, c = _controller({"model_predictive": {"real_days": 40}})
    c.policy = roles = _Roles(c.policy, c.env, exp.model_predictive.kappa)
    for _ in range(8):
        c.train()
    assert [r for r, _, _ in roles.days].count("plan") > 0


def test_the_trust_radius_grows_while_no_bill_beats_the_anchor():
    """trust_radius times trust_growth per trust_patience_days days without a cheaper bill, back
    to trust_radius when one comes; a plan stays within the radius of its start."""
    over = {"trust_radius": 0.1, "trust_growth": 2.0, "trust_patience_days": 2}
    exp, c = _controller({"model_predictive": over})
    policy, g = c.policy, np.asarray(exp.office.tariff, np.float64)
    obs = g.astype(np.float32)
    radii = []
    for cost in (50.0, 60.0, 60.0, 60.0, 60.0, 40.0, 45.0):
        d = policy.next_day(obs)
        points = policy.office.points_from_action(d.action[None, :])[0]
        policy.observe({"points": points, "demand_wh": np.full(HOURS, 100.0), "cost_usd": cost})
        radii.append(policy.radius(g))
    assert radii == [0.1, 0.1, 0.2, 0.2, 0.4, 0.1, 0.1]
    policy.stale[g.tobytes()] = 40  # 0.1 * 2^20: capped at the whole box
    assert policy.radius(g) == 2.0


@pytest.mark.parametrize(
    "overrides, field",
    [
        ({"model_predictive": {"prior": "no_such_bundle"}}, "model_predictive.prior"),
        ({"model_predictive": {"trust_growth": 0.5}}, "model_predictive.trust_growth"),
        ({"model_predictive": {"trust_patience_days": 0}}, "model_predictive.trust_patience_days"),
        ({"model_predictive": {"plan_from": "best"}}, "model_predictive.plan_from"),
    ],
)
def test_bad_prior_options_fail_in_one_line(overrides, field):
    with pytest.raises(ConfigError) as exc:
        load_experiment(PRIOR_SMOKE, overrides)
    assert field in str(exc.value) and "\n" not in str(exc.value)


def test_the_prior_needs_a_price_only_observation():
    from rllib_office.rl.prior import prior_actions

    scenario = load_scenario("officelearn-2021-rtp").model_copy(update={"observation": ("price", "round_day")})
    with pytest.raises(ConfigError, match="model_predictive.prior") as exc:
        prior_actions(BUNDLE, scenario)
    assert "\n" not in str(exc.value)


def test_the_registry_hands_the_policy_the_prior():
    from rllib_office.orchestration.training.controllers import build_controller
    from rllib_office.orchestration.training.resolve import resolve

    controller = build_controller(resolve(load_experiment(PRIOR_SMOKE)))
    try:
        assert controller.policy.prior is not None and controller.policy.prior.shape == (1, HOURS)
        assert mp.PLANNED in controller.train()
    finally:
        controller.stop()


def test_the_prior_policy_never_calls_the_simulators_response(monkeypatch):
    """The prior's table is made before the run (rl.prior, offline); while the policy runs, with
    its anchor and fallback, any call of the workers' response, the oracle or a baseline search
    raises (own_session.guard_simulator)."""
    _, c = _controller({"model_predictive": {"real_days": 40, "kappa": 1.0}})
    c.policy, calls = own_session.guard_simulator(monkeypatch, c.policy)
    for _ in range(8):
        c.train()
    assert calls["office"] >= 40  # the guard is on the path the office's days take
    inner = c.policy.policy
    assert inner.online.fits >= 3 and inner.planned > 0 and inner.screened_out > 0 and len(c.eval_log) > 0


def test_a_restored_prior_policy_continues_bit_for_bit(tmp_path):
    """Checkpoint mid-run (the anchor's days, the radius' counts, the prior's table with them),
    restore into a new controller: the same days follow as in the uninterrupted run."""
    over = {"model_predictive": {"real_days": 40, "trust_growth": 2.0, "trust_patience_days": 3}}
    _, whole = _controller(over)
    for _ in range(8):
        whole.train()
    _, first = _controller(over)
    for _ in range(3):
        first.train()
    first.save_checkpoint(str(tmp_path))
    _, second = _controller(over)
    second.load_checkpoint(str(tmp_path))
    for _ in range(5):
        second.train()
    a, b = second.day_log.frame(), whole.day_log.frame()
    assert a["cost_usd"].tolist() == b["cost_usd"].tolist()
    assert all(np.array_equal(x, y) for x, y in zip(a["points"], b["points"], strict=True))
    assert second.policy.stale == whole.policy.stale
    assert [c for c, _ in second.policy.best_billed.values()] == [c for c, _ in whole.policy.best_billed.values()]


def test_a_later_evening_advises_without_loading_rllib(tmp_path):
    """The prior's table is made the first day it is needed and kept in the advisor's state: an
    evening after the first fit that refits nothing, `rllib-office advise` in a fresh Python
    accepts the day and plans (cmaes loaded, without scipy.stats: rllib_office.cma) without
    importing Ray, RLlib or torch (the members predict from their numpy states), to the advice the
    same state gives in process."""
    from own_session import advise_in_fresh_python, loaded_of

    from rllib_office.control.meter_export import SimulatedMeter
    from rllib_office.control.meter_log import MeterDays, write_day_log
    from rllib_office.orchestration.advisor.advise import run_advice
    from rllib_office.orchestration.advisor.state import init_state

    exp = load_experiment(PRIOR_SMOKE, {"scenario": "paper"})
    folder, log = tmp_path / "state", tmp_path / "log.csv"
    init_state(folder, exp)
    meter, logged = SimulatedMeter({"scenario": "paper"}, exp.seed), MeterDays.empty()
    advice = run_advice(folder, None, None)
    for _ in range(exp.model_predictive.first_fit_days):  # then the fitted ensemble plans
        logged = logged.plus(meter.deploy(np.asarray(advice.points)))
        write_day_log(logged, log)
        advice = run_advice(folder, log, None)
    write_day_log(logged.plus(meter.deploy(np.asarray(advice.points))), log)  # a planned day, then the evening
    lines, loaded, _ = advise_in_fresh_python([folder, "--log", log, "--json"])
    assert not loaded_of(loaded, ("ray", "scipy.stats", "torch")), loaded_of(loaded, ("ray", "scipy.stats", "torch"))
    assert "cmaes" in loaded
    fresh = json.loads(lines[-1])
    assert fresh["new_days"] == 1 and advice.role in ("plan", "mean_plan", "anchor", "tou")
    assert fresh["role"] in ("plan", "mean_plan", "anchor", "tou") and fresh["bill"]["source"].startswith("ensemble")
    again = run_advice(folder, None, None)
    assert (again.points, again.role) == (fresh["points"], fresh["role"])
