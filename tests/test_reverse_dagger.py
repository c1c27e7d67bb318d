"""The online planning ensemble and Reverse DAgger SAC: the tracked error is honest (scored on days
no member has been fit on), the reverse schedule follows its rule, and a run killed with SIGKILL
resumes the same ensemble and the same schedule.

The ensemble tests are pure numpy/torch (no Ray); the runs use Ray on 2 CPUs.
"""

from __future__ import annotations

import json
import math
import os
import sys
from pathlib import Path

import numpy as np
import own_session
import pandas as pd
import pytest

from rllib_office.config_files import nested
from rllib_office.errors import ConfigError
from rllib_office.orchestration.config.experiment import Experiment, load_experiment
from rllib_office.planning.ensemble import OnlineEnsemble, PlanningEnsemble
from rllib_office.planning.fit import prediction_errors, random_days
from rllib_office.planning.schedule import ReverseSchedule
from rllib_office.planning.screen import ScreenRule
from rllib_office.sim.baselines import tou_points
from rllib_office.sim.scenario import load_scenario

EXPERIMENTS = Path(__file__).resolve().parents[1] / "tune_configs" / "experiments"
SMOKE = EXPERIMENTS / "reverse_dagger_sac_smoke.yaml"


def _small_ensemble() -> OnlineEnsemble:
    exp = load_experiment(SMOKE, {"ensemble": {"model_overrides": {"max_epochs": 40, "patience_epochs": 10}}})
    return OnlineEnsemble(exp.ensemble_config())


# -- the tracked error --------------------------------------------------------------------------
def test_tracked_error_is_scored_before_the_newest_days_enter_the_fit():
    """Each record is the error of the ensemble as it stood before the refit (fit on the older days
    only) on the days since the previous fit; the refit ensemble, which has seen them, does better."""
    online = _small_ensemble()
    cfg = online.config
    points, demand = random_days(online.office, 100, np.random.default_rng(7))
    online.add(points[: cfg.first_fit_days], demand[: cfg.first_fit_days])
    assert online.fits == 1 and not online.errors
    seen = cfg.first_fit_days
    while seen < len(points):
        before = PlanningEnsemble.from_state(online.ensemble.get_state())  # a copy, as it stands
        fitted = online.fitted_days
        assert all(m.config.data_days == fitted for m in before.members)  # no member saw a newer day
        new = slice(seen, seen + cfg.refit_every_days)
        (record,) = online.add(points[new], demand[new])
        seen = new.stop
        assert (record.day_from, record.day_to, record.fit_days) == (fitted, seen, fitted)
        honest = prediction_errors(before.predict(points[new]), online.office, points[new], demand[new])
        assert record.usd_per_day_mae == pytest.approx(honest["usd_per_day_mae"], rel=1e-12)
        assert record.mae_wh == pytest.approx(honest["mae_wh"], rel=1e-12)
        leaked = prediction_errors(online.ensemble.predict(points[new]), online.office, points[new], demand[new])
        assert leaked["mae_wh"] < record.mae_wh  # the refit has seen them: scoring after it would flatter
        assert online.fitted_days == seen == len(online.points)
    froms = [r.day_from for r in online.errors]
    assert froms == list(range(cfg.first_fit_days, len(points), cfg.refit_every_days))


def test_scoring_days_already_fit_on_is_refused():
    online = _small_ensemble()
    points, demand = random_days(online.office, online.config.first_fit_days, np.random.default_rng(1))
    online.add(points, demand)
    with pytest.raises(ValueError, match="were fit on"):
        online.score(0, len(points))


def test_ensemble_state_round_trips_and_refits_are_deterministic():
    a, b = _small_ensemble(), _small_ensemble()
    points, demand = random_days(a.office, 60, np.random.default_rng(3))
    a.add(points[:40], demand[:40])
    b.set_state(a.get_state())  # as a resumed run restores it
    a.add(points[40:], demand[40:])
    b.add(points[40:], demand[40:])
    assert a.errors == b.errors and a.fits == b.fits == 2
    np.testing.assert_array_equal(a.ensemble.predict(points), b.ensemble.predict(points))


# -- the reverse schedule -----------------------------------------------------------------------
@pytest.mark.parametrize(
    "error, ratio",
    [(None, 0.0), (1e9, 0.0), (25.0, 0.0), (25.5, 0.0), (22.0, 2.0), (17.5, 5.0), (13.0, 8.0),
     (10.0, 10.0), (3.0, 10.0), (0.0, 10.0)],
)  # fmt: skip
def test_reverse_schedule_follows_its_rule(error, ratio):
    """M(e) = max_ratio clip((high - e) / (high - low), 0, 1), 0 before an error exists; floor(M T) days."""
    s = ReverseSchedule(max_ratio=10.0, error_high=25.0, error_low=10.0)
    assert s.ratio(error) == pytest.approx(ratio, abs=1e-12)
    for t in (1, 7, 10):
        assert s.planning_days(error, t) == math.floor(ratio * t + 1e-9)


def test_reverse_schedule_rises_as_the_error_falls():
    s = ReverseSchedule(max_ratio=3.0, error_high=40.0, error_low=5.0)
    errors = np.linspace(45, 0, 50)
    ratios = [s.ratio(e) for e in errors]
    assert ratios[0] == 0 and ratios[-1] == 3.0 and all(b >= a for a, b in zip(ratios, ratios[1:], strict=False))
    assert s.planning_days(12.0, 10) == math.floor(3.0 * (40 - 12) / 35 * 10)  # floor(M T), not floor(M) T


def test_screen_rule_is_pessimistic_against_tou():
    """A candidate passes when mean + kappa sd of (its bill - TOU's), member by member, is <= 0;
    the first that passes is deployed, else the deterministic action if it passes, else TOU."""
    rule = ScreenRule(candidates=3, kappa=1.0)
    tou = np.array([80.0, 82.0])  # two members' bills of TOU's points
    costs = np.array([[79.0, 70.0, 60.0], [85.0, 76.0, 64.0]])  # D: (-1, 3), (-10, -6), (-20, -18)
    np.testing.assert_allclose(rule.bounds(costs, tou), [1.0 + 2.0, -8.0 + 2.0, -19.0 + 1.0])
    assert rule.choose(rule.bounds(costs, tou), 5.0) == ("candidate", 1)  # not 0: it failed
    assert rule.choose(np.array([0.5, 2.0, 1e-9]), -1.0) == ("deterministic", -1)
    assert rule.choose(np.array([0.5]), 0.1) == ("tou", -1)
    assert rule.choose(np.array([0.5, 0.0]), 3.0) == ("candidate", 1)  # <= 0 passes


@pytest.mark.parametrize(
    "overrides, field",
    [
        ({"ensemble": {"error_low_usd": 70.0}}, "error_low_usd (70.0) must be below error_high_usd"),
        ({"ensemble": {"members": 0}}, "ensemble.members"),
        ({"ensemble": {"refit_every_days": 25}}, "ensemble.refit_every_days: 25 must be a multiple"),
        ({"ensemble": {"bogus": 1}}, "ensemble.bogus: unknown field"),
        ({"ensemble": {"model_overrides": {"lr": 0}}}, "lr"),
        ({"ensemble": None, "planning": {"model": "planning_model", "initial_ratio": 1, "decay": 1}}, "takes no"),
    ],
)
def test_bad_reverse_dagger_config_fails_in_one_line_before_ray(overrides, field):
    with pytest.raises(ConfigError) as exc:
        load_experiment(SMOKE, overrides)
    assert field in str(exc.value) and "\n" not in str(exc.value)


# -- runs ---------------------------------------------------------------------------------------
def _results(run: Path) -> list[dict]:
    """Tune's results, one per iteration; where a killed session's last iterations were rerun
    after the restore, the rerun's."""
    from rllib_office.orchestration.training.tune_files import read_results

    (path,) = run.glob("tune/*/*/result.json")
    by_iteration = {r["training_iteration"]: r for r in read_results(path)}
    return [by_iteration[i] for i in sorted(by_iteration)]


def _check_schedule_and_ensemble(exp: Experiment, run: Path) -> None:
    """Every iteration added floor(M(e) T) planning days at its logged tracked error e, and the
    ensemble's records cover every real day after its first fit, once, in order."""
    e, per = exp.ensemble, exp.online.days_per_iteration
    rule = ReverseSchedule(e.max_ratio, e.error_high_usd, e.error_low_usd)
    results = _results(run)
    assert [r["real_days"] for r in results] == [per * (k + 1) for k in range(len(results))]
    total = 0
    for r in results:
        error = r.get("planning_error_usd_per_day")
        assert r["planning_ratio"] == pytest.approx(rule.ratio(error))
        total += rule.planning_days(error, per)
        assert r["planning_days"] == total == r["simulated_days"]
        assert r["planning_fits"] == (r["real_days"] >= e.first_fit_days) + max(
            0, (r["real_days"] - e.first_fit_days) // e.refit_every_days
        )
    assert total > 0, "no planning days: the schedule was never exercised"
    records = json.loads((run / "planning_ensemble" / "errors.json").read_text())
    bounds = list(range(e.first_fit_days, exp.online.real_days + 1, e.refit_every_days))
    assert [(r["day_from"], r["day_to"], r["fit_days"]) for r in records] == [
        (a, b, a) for a, b in zip(bounds, bounds[1:], strict=False)
    ]
    days = pd.read_parquet(run / "days.parquet")
    assert days["day"].tolist() == list(range(exp.online.real_days))  # planning days never enter it


@pytest.fixture(scope="module")
def reverse_run(ray_session, tmp_path_factory) -> tuple[Experiment, Path, dict]:
    from rllib_office.orchestration.training.train import run_experiment

    exp = load_experiment(SMOKE)
    out = tmp_path_factory.mktemp("reverse") / "run"
    return exp, out, run_experiment(exp, out, progress=False)


@pytest.mark.slow
def test_reverse_dagger_follows_the_schedule_from_its_tracked_error(reverse_run):
    exp, run, summary = reverse_run
    _check_schedule_and_ensemble(exp, run)
    assert summary["real_days"] == exp.online.real_days
    assert summary["planning_days"] == _results(run)[-1]["planning_days"]
    ens = summary["planning_ensemble"]
    assert ens["fits"] == 1 + (exp.online.real_days - exp.ensemble.first_fit_days) // exp.ensemble.refit_every_days
    assert ens["fitted_days"] == exp.online.real_days
    assert len(list((run / "planning_ensemble").glob("member_*/model.pt"))) == exp.ensemble.members
    assert "data_days_account" not in summary  # no data days outside SAC: its data cost is its own days


@pytest.mark.slow
def test_offline_reverse_dagger_starts_from_given_weights(reverse_run, tmp_path):
    from rllib_office.orchestration.training.train import run_experiment

    _, weights_run, weights_summary = reverse_run  # any finished run's final weights serve as "pretrained"
    exp = load_experiment(
        EXPERIMENTS / "offline_reverse_dagger_sac_smoke.yaml",
        {"init_from": str(weights_run), "online": {"real_days": 100}},
    )
    summary = run_experiment(exp, tmp_path / "run", progress=False)
    assert summary["kind"] == "offline_reverse_dagger_sac" and summary["real_days"] == 100
    assert summary["simulated_days_pretraining"] == weights_summary["simulated_days"]
    assert summary["simulated_days"] == summary["planning_days"] + weights_summary["simulated_days"]


@pytest.mark.slow
def test_disagreement_filter_drops_planning_days(ray_session, tmp_path):
    """With a tiny threshold every planning day is dropped and counted, none reaches the buffer."""
    from rllib_office.orchestration.training.train import run_experiment

    exp = load_experiment(SMOKE, {"online": {"real_days": 80}, "ensemble": {"max_disagreement_usd": 1e-9}})
    run_experiment(exp, tmp_path / "run", progress=False)
    last = _results(tmp_path / "run")[-1]
    assert last["planning_days"] == 0 == last["simulated_days"] and last["planning_days_filtered"] > 0


def _check_screening(exp: Experiment, run: Path) -> list[dict]:
    """Every real day from the first fit on went through the screen, once; the day table holds the
    points the screen chose, and a chosen candidate passed it (a failed one is never deployed)."""
    records = json.loads((run / "planning_ensemble" / "screening.json").read_text())
    assert [r["day"] for r in records] == list(range(exp.ensemble.first_fit_days, exp.online.real_days))
    days = pd.read_parquet(run / "days.parquet")
    scenario = load_scenario(exp.scenario)
    for r in records:
        # TOU of the day's tariff (a real-time-price office's drawn profile; None: the fixed one).
        tou = tou_points(scenario, None if r["tariff"] is None else np.asarray(r["tariff"]))
        np.testing.assert_array_equal(days["points"][r["day"]], r["points"])  # what was deployed
        bounds = np.asarray(r["bounds_usd"])  # each candidate's, then the deterministic action's
        assert r["failed"] == int((bounds[:-1] > 0).sum())
        if r["deployed"] == "candidate":  # the first candidate that passed, and it did pass
            assert np.all(bounds[: r["index"]] > 0) and bounds[r["index"]] <= 0
        if r["deployed"] == "candidate":
            assert r["bound_usd"] <= 0 and r["failed"] >= r["index"]  # the ones drawn before it failed
        elif r["deployed"] == "deterministic":
            assert r["bound_usd"] <= 0 and r["failed"] == r["candidates"]
        else:
            assert r["deployed"] == "tou" and r["failed"] == r["candidates"]
            np.testing.assert_allclose(r["points"], tou)
    last = _results(run)[-1]
    assert last["screened_days"] == len(records)
    assert last["screened_out_candidates"] == sum(r["failed"] for r in records)
    assert _check_bounds_against_tou(exp, run) > 0, "no checkpoint's ensemble screened a day: nothing recomputed"
    return records


def _check_bounds_against_tou(exp: Experiment, run: Path) -> int:
    """The screen's bounds are against TOU's points of the day: for the days a checkpoint's
    ensemble screened (from the day it was fit to its next refit), every candidate's and the
    deterministic action's recorded bound is recomputed from that ensemble's members, against TOU
    of the day's tariff. Returns how many days were checked."""
    from rllib_office.planning.model import load_planning_model
    from rllib_office.sim.office import Office

    records = {r["day"]: r for r in json.loads((run / "planning_ensemble" / "screening.json").read_text())}
    scenario, e = load_scenario(exp.scenario), exp.ensemble
    office = Office(scenario)
    checked = 0
    for saved in sorted(run.glob("tune/*/*/checkpoint_*/planning_ensemble")):
        fitted = json.loads((saved / "metadata.json").read_text())["fitted_days"]
        if not fitted:  # saved before the first fit: no members, nothing screened by it
            continue
        members = PlanningEnsemble([load_planning_model(m) for m in sorted(saved.glob("member_*"))])
        for day in range(fitted, fitted + e.refit_every_days):
            if day not in records:
                continue
            r = records[day]
            tariff = None if r["tariff"] is None else np.asarray(r["tariff"])
            points = np.vstack([r["screened_points"], tou_points(scenario, tariff)])
            bills = np.stack([office.outcome(points, d, tariff).cost_usd for d in members.predict_all(points)])
            d = bills[:, :-1] - bills[:, -1:]
            # float32 predictions in other batches: equal to about 1e-6 $ (another reference: $s off)
            np.testing.assert_allclose(r["bounds_usd"], d.mean(axis=0) + e.screen_kappa * d.std(axis=0), atol=1e-4)
            checked += 1
    return checked


@pytest.mark.slow
def test_screened_exploration_deploys_only_candidates_that_pass(ray_session, tmp_path):
    from rllib_office.orchestration.training.train import run_experiment

    exp = load_experiment(SMOKE, {"online": {"real_days": 100}, "ensemble": {"screen_candidates": 4}})
    run_experiment(exp, tmp_path / "run", progress=False)
    records = _check_screening(exp, tmp_path / "run")
    assert sum(r["failed"] for r in records) > 0, "nothing was screened out: the test saw no failing candidate"
    _check_schedule_and_ensemble(exp, tmp_path / "run")


# The screened smoke on real-time prices: the rtp test's run, and the resume test's uninterrupted run.
RTP_SCREENED = {"scenario": "officelearn-2021-rtp", "online.real_days": 100, "ensemble.screen_candidates": 4}


@pytest.fixture(scope="module")
def rtp_screened_run(ray_session, tmp_path_factory) -> tuple[Experiment, Path]:
    from rllib_office.orchestration.training.train import run_experiment

    exp = load_experiment(SMOKE, nested(RTP_SCREENED))  # as `--set` reads them
    out = tmp_path_factory.mktemp("rtp") / "run"
    run_experiment(exp, out, progress=False)
    return exp, out


@pytest.mark.slow
def test_screened_reverse_dagger_runs_on_real_time_prices_billing_each_days_tariff(rtp_screened_run):
    """On the rtp office every predicted bill is at the day's drawn tariff: the screen compares
    candidates with TOU of that day's tariff, and planning days are earned and trained on."""
    exp, run = rtp_screened_run
    records = _check_screening(exp, run)
    catalogue = load_scenario(exp.scenario).tariff_catalogue
    tariffs = np.asarray([r["tariff"] for r in records])
    assert all(any(np.array_equal(t, g) for g in catalogue) for t in tariffs)  # each a catalogue profile
    assert len(np.unique(tariffs, axis=0)) > 1  # the days' tariffs differ: not one fixed tariff
    assert _results(run)[-1]["planning_days"] > 0


def test_the_tracked_error_bills_each_day_at_its_own_tariff():
    """On real-time prices a day's predicted and real bills are at that day's tariff."""
    fast = {"max_epochs": 40, "patience_epochs": 10}
    exp = load_experiment(SMOKE, {"scenario": "officelearn-2021-rtp", "ensemble": {"model_overrides": fast}})
    online = OnlineEnsemble(exp.ensemble_config())
    cfg, catalogue = online.config, online.office.scenario.tariff_catalogue
    rng = np.random.default_rng(3)
    points, demand = random_days(online.office, cfg.first_fit_days + cfg.refit_every_days, rng)
    profiles = rng.integers(len(catalogue), size=len(points))
    first = slice(0, cfg.first_fit_days)
    online.add(points[first], demand[first], profiles[first])
    before = PlanningEnsemble.from_state(online.ensemble.get_state())
    new = slice(cfg.first_fit_days, len(points))
    (record,) = online.add(points[new], demand[new], profiles[new])
    p, d, g = points[new], demand[new], catalogue[profiles[new]]
    honest = prediction_errors(before.predict(p), online.office, p, d, g)
    assert record.usd_per_day_mae == pytest.approx(honest["usd_per_day_mae"], rel=1e-12)
    one = prediction_errors(before.predict(p), online.office, p, d, np.broadcast_to(catalogue[0], g.shape))
    assert record.usd_per_day_mae != pytest.approx(one["usd_per_day_mae"], rel=1e-6)
    state = online.get_state()
    again = OnlineEnsemble(cfg)
    again.set_state(state)
    np.testing.assert_array_equal(again.profiles, profiles)


@pytest.mark.slow
def test_resume_after_kill_continues_the_ensemble_and_the_schedule(rtp_screened_run, tmp_path):
    """`rllib-office train` of the screened smoke on real-time prices (every stream drawn: the
    office's profiles, the screened days' office, the planning envs' profiles), killed (SIGKILL)
    past the first fits and run again: restored, it continues the ensemble, the schedule and the
    screening, and deploys the uninterrupted run's days (the module's run of the same config and
    seed), day for day: the same points and bills."""
    from rllib_office.orchestration.training.tune_files import read_results

    exp, whole = rtp_screened_run
    run = tmp_path / "run"
    cmd = [sys.executable, "-m", "rllib_office.cli", "train", str(SMOKE), "--out", str(run), "--num-cpus", "2",
           "--set", "online.checkpoint_every_iterations=1",
           "--set", f"online.checkpoints_to_keep={own_session.KEEP_ALL}"]  # fmt: skip
    cmd += [a for k, v in RTP_SCREENED.items() for a in ("--set", f"{k}={v}")]
    env = {**os.environ, "RAY_ADDRESS": "", "TUNE_GLOBAL_CHECKPOINT_S": "1"}  # Tune's state: every second
    own_session.kill_once_restorable(cmd, env, run, checkpoint_every=3)  # past the first fits
    assert not (run / "summary.json").exists()
    second = own_session.run(cmd, env, timeout=600)
    assert second.returncode == 0, second.stderr[-2000:]
    (path,) = run.glob("tune/*/*/result.json")
    resumed = [r for r in read_results(path) if r["iterations_since_restore"] < r["training_iteration"]]
    assert resumed, "the second session started from day 0, not from a checkpoint"
    assert resumed[0]["planning_fits"] > 0  # the restored ensemble, not a fresh one
    assert resumed[0]["planning_days"] > 0  # ... with planning envs drawing profiles, to continue
    own_session.assert_the_uninterrupted_days(run, whole)
    _check_schedule_and_ensemble(exp, run)  # records cover every day once: the ensemble continued
    _check_screening(exp, run)  # ... and so does the screening, its records and its count


@pytest.mark.slow
def test_a_checkpoint_carries_the_screened_days_office(ray_session):
    """On a noisy office the screened days draw from the driver's copy of the office: a restored
    run continues its draws and its pending day (it started a fresh office before)."""
    from rllib_office.orchestration.training.algo_config import algorithm_config

    over = {"scenario": "officelearn-2021-noisy", "online": {"real_days": 100}, "ensemble": {"screen_candidates": 4}}
    exp = load_experiment(SMOKE, over)
    algo = algorithm_config(exp).build_algo()
    other = algorithm_config(exp).build_algo()
    try:
        while algo.deployment.screened.get_state() is None:
            algo.train()
        for _ in range(2):
            algo.train()
        state = algo.get_state()
        saved = algo.deployment.screened.get_state()
        assert other.deployment.screened.get_state() is None
        other.set_state(state)
        restored = other.deployment.screened.get_state()
        assert restored["np_random"] == saved["np_random"] and restored["profile"] == saved["profile"]
        np.testing.assert_array_equal(restored["prev_demand"], saved["prev_demand"])
        np.testing.assert_array_equal(other.deployment.screened.observation, algo.deployment.screened.observation)
    finally:
        algo.stop()
        other.stop()
