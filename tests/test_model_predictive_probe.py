"""Conservative probes and rank inputs (model_predictive.probe, planning inputs: ranks): a probe
day is deployed only where the budget affords it, the drawn member bills it below the anchor and
it passes the screen against TOU's points; probes are at most one in `every_days`; a rank model
reads only the order of the day's points; the state with probes restores bit for bit; bad
options fail in one line."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch

from rllib_office.errors import ConfigError
from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.planning.config import load_planning_config
from rllib_office.planning.model import PlanningModel, model_inputs
from rllib_office.planning.model_predictive import model_predictive_controller
from rllib_office.planning.screen import ScreenRule
from rllib_office.sim.baselines import tou_action
from rllib_office.sim.scenario import HOURS

EXPERIMENTS = Path(__file__).resolve().parents[1] / "tune_configs" / "experiments"
PRIOR_SMOKE = EXPERIMENTS / "model_predictive_prior_smoke.yaml"
PROBE = {"every_days": 3, "window_days": 100, "margin_usd": 2.0, "gain_usd": 0.0, "sigma0": 0.5, "start": "anchor",
         "backoff": 1.0}  # fmt: skip


def _controller(probe: dict | None = None, **more):
    from rllib_office.rl.prior import prior_actions

    over = {"model_predictive": {"real_days": 60, "probe": {**PROBE, **(probe or {})}, **more}}
    exp = load_experiment(PRIOR_SMOKE, over)
    m = exp.model_predictive
    return exp, model_predictive_controller(
        m, exp.model_predictive_ensemble(), exp, exp.seed, prior_actions(m.prior, exp.office)
    )


def _assert_no_probe_fails_the_screen(probe: dict) -> None:
    """The run of these probe options with every probe's plan given an infinite screen bound (the
    other days' plans as before) deploys no probe."""
    _, c = _controller(probe)
    policy, probe_of = c.policy, c.policy.probe

    def failing_probe(tariff):
        policy.bounds = lambda actions, tariff, bills=None: np.full(len(actions), np.inf)  # `bound`'s too
        try:
            return probe_of(tariff)
        finally:
            del policy.bounds

    policy.probe = failing_probe
    while len(c.day_log) < 60:
        c.train()
    assert policy.probes == 0 and policy.planned > 0


class _Probes:
    """The policy seen from outside: on each day after the first fit, whether the budget affords
    a probe (recomputed here from the bills the office sent and the members' TOU bills), and for
    each probe day the screen and the drawn member's bill against the anchor's."""

    def __init__(self, policy, env) -> None:
        self.policy, self.env = policy, env
        self.bills: list[tuple[np.ndarray, float]] = []  # each day's tariff and bill, as the office sent them
        self.probe_days: list[int] = []
        self.refused = 0  # days after the first fit the budget did not afford
        self._tariff: np.ndarray | None = None

    def _affordable(self, g: np.ndarray) -> bool:
        o, p = self.policy.options.probe, self.policy
        days = self.bills[-(o.window_days - 1) :] + [(g, None)]
        tou = [float(p.member_bills(tou_action(self.env.scenario, t)[None, :], t).min()) for t, _ in days]
        worst = max(c for _, c in self.bills)
        return (sum(c for _, c in days[:-1]) + worst) / len(days) <= np.mean(tou) - o.margin_usd

    def next_day(self, obs):
        g = self.env.day_tariff()
        g = np.asarray(self.env.scenario.tariff if g is None else g, np.float64)
        p = self.policy
        affordable = p.online.ensemble is not None and self._affordable(g)
        self.refused += int(p.online.ensemble is not None and not affordable)
        anchor_bill = p.best_billed[g.tobytes()][0] if g.tobytes() in p.best_billed else None
        d = p.next_day(obs)
        if d.role == "probe":
            assert affordable, "a probe the budget did not afford"
            assert not self.probe_days or len(self.bills) - self.probe_days[-1] >= p.options.probe.every_days
            bills = p.member_bills(np.stack([d.action, tou_action(self.env.scenario, g)]), g)
            assert ScreenRule(1, p.options.kappa).bounds(bills[:, :1], bills[:, 1])[0] <= 0, (
                "a probe failing the screen"
            )
            assert bills[d.trial, 0] <= anchor_bill - p.options.probe.gain_usd, (
                "a probe the member bills above the anchor"
            )
            self.probe_days.append(len(self.bills))
        self._tariff = g
        return d

    def observe(self, outcome):
        self.bills.append((self._tariff, float(outcome["cost_usd"])))
        return self.policy.observe(outcome)

    def __getattr__(self, name):
        return getattr(self.policy, name)


@pytest.mark.slow
def test_a_probe_is_deployed_only_where_the_budget_the_member_and_the_screen_allow():
    """End to end on the loop: probes happen, each affordable, each passing the screen, each
    below the anchor for its member, at most one in every_days; the budget refuses some days."""
    _, c = _controller({"margin_usd": 12.0})
    c.policy = seen = _Probes(c.policy, c.env)
    while len(c.day_log) < 60:
        c.train()
    assert len(seen.probe_days) > 0 and seen.policy.probes == len(seen.probe_days)
    assert seen.refused > 0  # the budget binds on this run: a break of it shows
    assert seen.policy.metrics()["probe_days"] == len(seen.probe_days)
    # The same run with every probe's plan failing the screen (the other days' plans as before):
    # no probe is deployed.
    _assert_no_probe_fails_the_screen({"margin_usd": 12.0})


def test_without_probes_no_day_is_a_probe():
    exp = load_experiment(PRIOR_SMOKE, {"model_predictive": {"real_days": 30}})
    assert exp.model_predictive.probe is None
    from rllib_office.rl.prior import prior_actions

    m = exp.model_predictive
    c = model_predictive_controller(
        m, exp.model_predictive_ensemble(), exp, exp.seed, prior_actions(m.prior, exp.office)
    )
    while len(c.day_log) < 30:
        c.train()
    assert c.policy.probes == 0


def test_a_restored_policy_with_probes_continues_bit_for_bit(tmp_path):
    _, whole = _controller()
    while len(whole.day_log) < 60:
        whole.train()
    assert whole.policy.probes > 0
    _, first = _controller()
    for _ in range(5):
        first.train()
    first.save_checkpoint(str(tmp_path))
    _, second = _controller()
    second.load_checkpoint(str(tmp_path))
    while len(second.day_log) < 60:
        second.train()
    a, b = second.day_log.frame(), whole.day_log.frame()
    assert a["cost_usd"].tolist() == b["cost_usd"].tolist()
    assert all(np.array_equal(x, y) for x, y in zip(a["points"], b["points"], strict=True))


def test_ranks_are_the_order_of_the_days_points_ties_to_the_earlier_hour():
    p = torch.tensor([[3.0, 1.0, 1.0, 9.0, 0.0, 5.0, 5.0, 2.0, 8.0, 7.0]], dtype=torch.float64)
    ranks = model_inputs(p, "ranks")[0].numpy() * (HOURS - 1)
    assert ranks.tolist() == [4, 1, 2, 9, 0, 5, 6, 3, 8, 7]
    both = model_inputs(p, "points_and_ranks")
    assert both.shape == (1, 2 * HOURS) and torch.equal(both[:, :HOURS], p)
    assert torch.equal(model_inputs(p, "points"), p)


def test_a_rank_model_reads_only_the_order_of_the_points():
    """Two days with the same order of points get the same predicted demand from a rank model
    (not from a points model); its statistics are of the ranks."""
    rng = np.random.default_rng(0)
    points = rng.uniform(0, 10, (50, HOURS))
    demand = rng.uniform(20, 150, (50, HOURS))
    same_order = 0.5 * points + 1.0  # every day's order kept
    for inputs, equal in (("ranks", True), ("points", False)):
        model = PlanningModel(load_planning_config("ensemble_member", {"inputs": inputs}))
        model.set_statistics(points, demand)
        a, b = model.predict(points), model.predict(same_order)
        assert np.allclose(a, b) == equal, inputs


@pytest.mark.parametrize(
    "overrides, field",
    [
        ({"model_predictive": {"probe": {**PROBE, "every_days": 0}}}, "model_predictive.probe.every_days"),
        ({"model_predictive": {"probe": {**PROBE, "sigma0": 3.0}}}, "model_predictive.probe.sigma0"),
        ({"model_predictive": {"probe": {**PROBE, "margin": 1.0}}}, "model_predictive.probe.margin"),
        ({"model_predictive": {"probe": {"every_days": 5}}}, "model_predictive.probe.window_days"),
        ({"model_predictive": {"model_overrides": {"inputs": "rank"}}}, "inputs"),
    ],
)
def test_bad_probe_options_fail_in_one_line(overrides, field):
    with pytest.raises(ConfigError) as exc:
        load_experiment(PRIOR_SMOKE, overrides).model_predictive_ensemble()
    assert field in str(exc.value) and "\n" not in str(exc.value)


@pytest.mark.parametrize("bundle, above", [("pretrain_sac_rtp", 0), ("pretrain_sac", 8)])
def test_the_rtp_prior_bills_below_tou_on_every_price_profile(bundle, above):
    """The shipped rtp bundle's action (the rtp prior of model_predictive_prior_probe_rtp.yaml)
    bills below TOU's points on each of the catalogue's 20 profiles; the paper bundle's does not."""
    from rllib_office.pretrained import shipped_pretraining
    from rllib_office.rl.prior import prior_actions
    from rllib_office.sim.office import Office
    from rllib_office.sim.scenario import load_scenario

    scenario = load_scenario("officelearn-2021-rtp")
    office, table = Office(scenario), prior_actions(shipped_pretraining(bundle), scenario)

    def bill(action, g):
        points = office.points_from_action(np.asarray(action, np.float64)[None, :])
        return float(office.outcome(points, office.mean_demand(points), g[None, :]).cost_usd[0])

    worse = [
        i for i, g in enumerate(scenario.tariff_catalogue) if bill(table[i], g) >= bill(tou_action(scenario, g), g)
    ]
    assert len(worse) == above, worse
    assert load_experiment("model_predictive_prior_probe_rtp").model_predictive.prior == str(
        shipped_pretraining("pretrain_sac_rtp")
    )


def test_the_probe_smoke_runs_through_the_registry_with_rank_members():
    """The smoke experiment, built as `rllib-office train` builds it: rank members, probes counted
    in its results, every real day deployed once."""
    from rllib_office.orchestration.training.controllers import build_controller
    from rllib_office.orchestration.training.resolve import resolve

    exp = load_experiment(EXPERIMENTS / "model_predictive_prior_probe_smoke.yaml")
    controller = build_controller(resolve(exp))
    try:
        while len(controller.day_log) < exp.model_predictive.real_days:
            result = controller.train()
        policy = controller.policy
        assert policy.online.config.member.inputs == "ranks" and policy.options.probe.every_days == 3
        assert result["probe_days"] == policy.probes > 0
        assert controller.day_log.frame()["day"].tolist() == list(range(exp.model_predictive.real_days))
    finally:
        controller.stop()


@pytest.mark.slow
def test_a_least_seen_hour_probe_moves_only_the_hour_whose_demand_varied_least():
    """probe.plan: least_seen_hour: each probe is the anchor with one hour's action redrawn, the
    hour whose demand spanned the smallest range over the days so far; it passes the screen
    against TOU's points and the budget, with no gain asked of a member."""
    _, c = _controller({"plan": "least_seen_hour", "margin_usd": 12.0})
    policy, next_day, seen = c.policy, c.policy.next_day, []

    def checked(obs):
        g = np.asarray(c.env.scenario.tariff, np.float64)
        anchor = policy.anchor(g)
        d = policy.online.demand
        hour = int(np.argmin(d.max(axis=0) - d.min(axis=0))) if len(d) else None
        affordable = policy.online.ensemble is not None and policy.probe_affordable(g)
        deploy = next_day(obs)
        if deploy.role == "probe":
            assert affordable
            moved = np.flatnonzero(deploy.action != anchor)
            assert moved.tolist() in ([hour], []), (moved, hour)
            bills = policy.member_bills(np.stack([deploy.action, tou_action(c.env.scenario, g)]), g)
            assert ScreenRule(1, policy.options.kappa).bounds(bills[:, :1], bills[:, 1])[0] <= 0
            seen.append(hour)
        return deploy

    policy.next_day = checked
    while len(c.day_log) < 60:
        c.train()
    assert len(seen) > 0 and policy.probes == len(seen)
    # With every probe failing the screen, none is deployed.
    _assert_no_probe_fails_the_screen({"plan": "least_seen_hour", "margin_usd": 12.0})


@pytest.mark.parametrize("after_days, redrawn", [(None, True), (6, True), (7, False)])
def test_thompson_else_least_seen_hour_redraws_only_where_thompson_finds_nothing(after_days, redrawn):
    """probe.plan: thompson_else_least_seen_hour: a due probe (here 6 days after the last) is
    thompson's plan where it passes its gate and the screen; else the anchor with its least-seen
    hour redrawn, where `redraw_after_days` allows it (null: always; else only that many days after
    the last probe)."""
    _, c = _controller({"plan": "thompson_else_least_seen_hour", "redraw_after_days": after_days})
    policy = c.policy
    while len(c.day_log) < 15:  # past the first fit (day 10)
        c.train()
    g = np.asarray(c.env.scenario.tariff, np.float64)
    policy.probe_affordable = lambda tariff: True
    planned = np.full(HOURS, 0.25)
    policy._thompson_probe = lambda *args: planned.copy()
    policy.last_probe_day = policy.days - 6
    assert np.array_equal(policy.probe(g).action, planned)  # thompson's plan where it passes
    policy._thompson_probe = lambda *args: None
    policy.last_probe_day = policy.days - 6
    probe = policy.probe(g)
    assert (probe is not None) == redrawn
    if redrawn:
        moved = np.flatnonzero(probe.action != policy.anchor(g))
        assert moved.tolist() in ([policy.least_seen_hour()], [])


@pytest.mark.parametrize("plan, falls_back", [("unseen_swap", False), ("unseen_swap_else_thompson", True)])
def test_swap_probes_end_with_the_anchors_swaps_unless_thompson_follows(plan, falls_back):
    """probe.plan: unseen_swap: a due probe is a swap of two of the anchor's hours while an order
    of them is unseen, and none once every swap's order is in the log (no Thompson plan);
    unseen_swap_else_thompson: thompson's plan then."""
    _, c = _controller({"plan": plan})
    policy = c.policy
    while len(c.day_log) < 15:  # past the first fit (day 10)
        c.train()
    g = np.asarray(c.env.scenario.tariff, np.float64)
    policy.probe_affordable = lambda tariff: True
    policy.bounds = lambda actions, tariff, bills=None: np.zeros(len(actions))  # every plan passes the screen
    planned = np.full(HOURS, 0.25)
    policy._thompson_probe = lambda *args: planned.copy()
    policy.last_probe_day = policy.days - 6
    anchor = policy.anchor(g)
    moved = np.flatnonzero(policy.probe(g).action != anchor)
    assert len(moved) == 2  # a swap while one is unseen, either plan
    i, j = np.triu_indices(HOURS, 1)
    every = np.repeat(anchor[None, :], len(i), axis=0)
    every[np.arange(len(i)), i], every[np.arange(len(i)), j] = anchor[j], anchor[i]
    policy.online.points = np.concatenate([policy.online.points, policy.office.points_from_action(every)])
    policy.last_probe_day = policy.days - 6
    probe = policy.probe(g)
    assert (probe is not None) == falls_back
    if falls_back:
        assert np.array_equal(probe.action, planned)


@pytest.mark.parametrize("above, refit", [(1.0, True), (-1.0, False)])
def test_a_day_billed_above_its_prediction_by_the_threshold_refits_at_once(above, refit):
    """refit_on_surprise_usd: a day whose bill exceeds the members' mean prediction of it by more
    than the threshold refits the ensemble at once (its fit count up by one, the day among the
    fitted days); a day within the threshold waits for the schedule."""
    _, c = _controller(None, refit_on_surprise_usd=5.0)
    policy = c.policy
    while len(c.day_log) < 12:  # past the first fit (day 10), not at a scheduled refit
        c.train()
    assert not policy.online.due()
    obs, _ = c.env.reset(seed=0)
    deploy = policy.next_day(obs)
    g = policy._open_tariff
    predicted = float(policy.member_bills(deploy.action[None, :], g).mean())
    points = policy.office.points_from_action(deploy.action[None, :])[0]
    fits, days, fitted = policy.online.fits, len(policy.online.points), policy.online.fitted_days
    outcome = {"points": points, "demand_wh": policy.predict_all(points[None, :]).mean(axis=0)[0],
               "cost_usd": predicted + 5.0 + above}  # fmt: skip
    policy.observe(outcome)
    assert policy.online.fits == fits + int(refit)
    assert policy.online.fitted_days == (days + 1 if refit else fitted)


def test_a_policy_pickled_before_its_newer_options_existed_restores_with_their_defaults():
    """An advisor's state or a checkpoint pickled by code whose options lacked a field (here
    refit_on_surprise_usd, probe.redraw_after_days, the members' inputs) unpickles with each
    field's default (ConfigModel.__setstate__) and goes on deciding and learning days."""
    import pickle

    _, c = _controller({"plan": "thompson_else_least_seen_hour", "redraw_after_days": 4}, refit_on_surprise_usd=5.0)
    while len(c.day_log) < 12:
        c.train()
    policy = c.policy
    del policy.options.__dict__["refit_on_surprise_usd"]
    del policy.options.probe.__dict__["redraw_after_days"]
    del policy.online.config.member.__dict__["inputs"]
    old = pickle.loads(pickle.dumps(policy))
    assert old.options.refit_on_surprise_usd is None and old.options.probe.redraw_after_days is None
    assert old.online.config.member.inputs == "points"  # the default of models saved before the field
    obs, _ = c.env.reset(seed=0)
    deploy = old.next_day(obs)
    points = old.office.points_from_action(deploy.action[None, :])[0]
    old.observe({"points": points, "demand_wh": old.predict_all(points[None, :]).mean(axis=0)[0], "cost_usd": 50.0})
    assert old.days == policy.days + 1


@pytest.mark.slow
def test_an_unseen_swap_probe_swaps_two_hours_of_the_anchor_into_an_order_no_day_showed():
    """probe.plan: unseen_swap_else_thompson: a probe that moves the anchor's order is the anchor
    with two hours' actions swapped into an order of the points no earlier real day showed, of the
    swaps passing the screen the one the lowest member bills least, and it passes the screen
    against TOU's points; with every swap's order in the log there is no swap to probe."""
    _, c = _controller({"plan": "unseen_swap_else_thompson", "margin_usd": 12.0})
    policy, next_day, swaps = c.policy, c.policy.next_day, []
    i, j = np.triu_indices(HOURS, 1)

    def orders(actions: np.ndarray) -> list[bytes]:
        return [r.tobytes() for r in policy.ranks(policy.office.points_from_action(np.atleast_2d(actions)))]

    def every_swap(anchor: np.ndarray) -> np.ndarray:
        every = np.repeat(anchor[None, :], len(i), axis=0)
        every[np.arange(len(i)), i], every[np.arange(len(i)), j] = anchor[j], anchor[i]
        return every

    def checked(obs):
        g = np.asarray(c.env.scenario.tariff, np.float64)
        anchor, seen = policy.anchor(g), {r.tobytes() for r in policy.ranks(policy.online.points)}
        deploy = next_day(obs)
        moved = np.flatnonzero(deploy.action != anchor)
        if deploy.role == "probe" and len(moved) == 2 and np.array_equal(deploy.action[moved], anchor[moved[::-1]]):
            assert orders(deploy.action)[0] not in seen, "a swap into an order the log had shown"
            every = every_swap(anchor)
            fresh = [k for k, r in enumerate(orders(every)) if r not in seen]
            optimistic = policy.member_bills(every[fresh], g).min(axis=0)
            mine = policy.member_bills(deploy.action[None, :], g).min()
            better = [k for k, b in zip(fresh, optimistic, strict=True) if b < mine and policy.bound(every[k], g) <= 0]
            assert not better, "a swap the members bill above one that passes the screen"
            bills = policy.member_bills(np.stack([deploy.action, tou_action(c.env.scenario, g)]), g)
            assert ScreenRule(1, policy.options.kappa).bounds(bills[:, :1], bills[:, 1])[0] <= 0
            swaps.append(policy.days)
        return deploy

    policy.next_day = checked
    while len(c.day_log) < 60:
        c.train()
    assert swaps, "no swap probe in 60 days"
    g = np.asarray(c.env.scenario.tariff, np.float64)
    shown = policy.office.points_from_action(every_swap(policy.anchor(g)))
    policy.online.points = np.concatenate([policy.online.points, shown])
    assert policy.unseen_swap(g) is None
    _assert_no_probe_fails_the_screen({"plan": "unseen_swap_else_thompson", "margin_usd": 12.0})
