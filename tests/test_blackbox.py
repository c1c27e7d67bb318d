"""Black-box controllers (CMA-ES, TPE, GP, random search): reproducible, resumable bit for bit,
validated in one line, and CMA-ES learns from the bills; SAC's paid-for exploration options."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from rllib_office.blackbox.controller import BlackBoxController
from rllib_office.config_files import read_config
from rllib_office.control.tables import DAY_COLUMNS
from rllib_office.errors import ConfigError
from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.sim.baselines import all_baselines
from rllib_office.sim.scenario import load_scenario

EXPERIMENTS = Path(__file__).resolve().parents[1] / "tune_configs" / "experiments"
# Short runs per kind (GP's fit is slow: few days, few startup candidates).
SHORT = {
    "cmaes": {"blackbox": {"real_days": 60}},
    "tpe": {"blackbox": {"real_days": 40}, "tpe": {"n_startup_trials": 5}},
    "gp": {"blackbox": {"real_days": 10, "days_per_iteration": 5}, "gp": {"n_startup_trials": 5}},
    "random_search": {"blackbox": {"real_days": 40}},
}


def _days(kind: str, overrides: dict, iterations: int | None = None) -> pd.DataFrame:
    exp = load_experiment(EXPERIMENTS / f"{kind}_smoke.yaml", overrides)
    c = BlackBoxController(exp.blackbox_run())
    n = iterations or exp.blackbox.real_days // exp.blackbox.days_per_iteration
    for _ in range(n):
        c.train()
    return c.day_log.frame()


def _same(a: pd.DataFrame, b: pd.DataFrame) -> bool:
    return a["cost_usd"].tolist() == b["cost_usd"].tolist() and all(
        np.array_equal(x, y) for x, y in zip(a["points"], b["points"], strict=True)
    )


@pytest.mark.slow
@pytest.mark.parametrize("kind", list(SHORT))
def test_each_optimizer_is_reproducible_per_seed(kind):
    a, b = _days(kind, SHORT[kind]), _days(kind, SHORT[kind])
    assert _same(a, b)
    other = _days(kind, {**SHORT[kind], "seed": 1})
    assert not _same(a, other)
    # TOU's points are the first candidate (start_from: tou), for every sampler.
    tou = all_baselines(load_scenario("officelearn-2021"))["tou"]
    assert a["cost_usd"].iloc[0] == pytest.approx(tou.usd_per_day)


CONTEXTUAL = {"blackbox": {**SHORT["cmaes"]["blackbox"], "context": "observation"}, "scenario": "officelearn-2021-rtp"}


@pytest.mark.parametrize(
    ("kind", "scenario", "extra"),
    [
        *((k, "officelearn-2021", {}) for k in SHORT),
        ("cmaes", "officelearn-2021-noisy", {}),
        ("cmaes", "officelearn-2021-rtp", {}),
        ("cmaes", "officelearn-2021-rtp", CONTEXTUAL),
    ],
    ids=[*SHORT, "cmaes-noisy", "cmaes-rtp", "cmaes-rtp-per-profile"],
)
def test_restored_state_continues_bit_for_bit(kind, scenario, extra, tmp_path):
    """The search (study, sampler RNG), tables and offices in a checkpoint: the same days follow,
    on a noisy office (its draws) and a real-time-price one (the day's pending price profile) too,
    with one search or one per profile."""
    over = {**SHORT[kind], "scenario": scenario, **extra}
    exp = load_experiment(EXPERIMENTS / f"{kind}_smoke.yaml", over)
    n = exp.blackbox.real_days // exp.blackbox.days_per_iteration
    whole = _days(kind, over)
    first = BlackBoxController(exp.blackbox_run())
    for _ in range(n // 2):
        first.train()
    first.save_checkpoint(str(tmp_path))
    second = BlackBoxController(exp.blackbox_run())
    second.load_checkpoint(str(tmp_path))
    for _ in range(n - n // 2):
        second.train()
    assert _same(second.day_log.frame(), whole)
    assert second.day_log.frame()["day"].tolist() == list(range(exp.blackbox.real_days))


def test_incumbent_needs_its_rechecks_and_commit_deploys_it():
    """incumbent_min_days=2: the incumbent (what the evaluations deploy) was billed twice at least;
    explore_every_days=3: a new point at most every third day, the incumbent on the others."""
    over = {"blackbox": {"real_days": 60, "incumbent_min_days": 2, "explore_every_days": 3, "eval_every_days": 10}}
    exp = load_experiment(EXPERIMENTS / "random_search_smoke.yaml", over)
    c = BlackBoxController(exp.blackbox_run())
    for _ in range(6):
        c.train()
    pts = [tuple(p) for p in c.day_log.frame()["points"]]
    evals = c.eval_log.frame()
    assert len(evals) == 6
    for day, p in zip(evals["day"], evals["points"], strict=True):
        assert pts[:day].count(tuple(p)) >= 2, day
    new = [d for d in range(len(pts)) if pts[d] not in pts[:d]]
    assert len(new) <= 60 // 3 and all((d + 1) % 3 == 0 or d < 3 for d in new)
    assert max(pts.count(p) for p in set(pts)) > 10  # the incumbent, on the commit days


@pytest.mark.slow
def test_short_cmaes_run_finds_points_that_beat_tou():
    """Told each day's bill, CMA-ES moves away from TOU towards cheaper days: its best day and its
    last 100 deployed days beat TOU (uninformed search around TOU deploys worse than TOU)."""
    days = _days("cmaes", {"blackbox": {"real_days": 250}})
    tou = all_baselines(load_scenario("officelearn-2021"))["tou"].usd_per_day
    cost = days["cost_usd"].to_numpy()
    assert cost.min() < 0.8 * tou
    assert cost[150:].mean() < tou


def _checkpoint_known_to_tune(run: Path) -> bool:
    checkpoints = sorted(run.glob("tune/*/*/checkpoint_*"))
    states = list(run.glob("tune/*/experiment_state-*.json"))
    return len(checkpoints) >= 2 and max(s.stat().st_mtime for s in states) > checkpoints[1].stat().st_mtime


@pytest.mark.slow
def test_resume_after_kill_gives_the_uninterrupted_days(tmp_path):
    """`rllib-office train` killed (SIGKILL) and run again: the days are those of one unbroken run."""
    run = tmp_path / "run"
    sets = {"blackbox.real_days": 600, "blackbox.days_per_iteration": 1, "blackbox.checkpoint_every_iterations": 5}
    cmd = [sys.executable, "-m", "rllib_office.cli", "train", str(EXPERIMENTS / "cmaes_smoke.yaml"), "--out", str(run)]
    cmd += ["--num-cpus", "1"] + [a for k, v in sets.items() for a in ("--set", f"{k}={v}")]
    env = {**os.environ, "RAY_ADDRESS": "", "TUNE_GLOBAL_CHECKPOINT_S": "1"}
    first = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True, env=env)
    deadline = time.time() + 240
    while not _checkpoint_known_to_tune(run) and time.time() < deadline and first.poll() is None:
        time.sleep(0.2)
    assert first.poll() is None, "the run ended before it could be killed"
    os.killpg(first.pid, signal.SIGKILL)
    first.wait()
    assert not (run / "summary.json").exists()
    second = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=env)
    assert second.returncode == 0, second.stderr[-2000:]
    results = [json.loads(line) for f in run.glob("tune/*/*/result.json") for line in f.read_text().splitlines()]
    assert any(r["iterations_since_restore"] < r["training_iteration"] for r in results), "restarted from day 0"
    days = pd.read_parquet(run / "days.parquet")
    assert tuple(days.columns) == DAY_COLUMNS
    whole = _days("cmaes", {"blackbox": {"real_days": 600, "days_per_iteration": 1}})
    assert days["day"].tolist() == list(range(600)) and _same(days, whole)
    summary = json.loads((run / "summary.json").read_text())
    assert summary["kind"] == "cmaes" and summary["real_days"] == 600 and summary["simulated_days"] == 0
    evals = pd.read_parquet(run / "evals.parquet")  # the incumbent: the best day billed so far
    assert evals["cost_usd"].iloc[-1] == pytest.approx(days["cost_usd"].min())


@pytest.mark.parametrize(
    "name, overrides, field",
    [
        ("cmaes_smoke.yaml", {"cmaes": {"sigma0": -1}}, "cmaes.sigma0"),
        ("cmaes_smoke.yaml", {"cmaes": {"popsize": 1}}, "cmaes.popsize"),
        ("cmaes_smoke.yaml", {"cmaes": {"sigmaa": 1}}, "cmaes.sigmaa: unknown field; did you mean 'sigma0'?"),
        ("tpe_smoke.yaml", {"tpe": {"n_startup_trials": -1}}, "tpe.n_startup_trials"),
        ("gp_smoke.yaml", {"gp": {"deterministic_objective": "maybe"}}, "gp.deterministic_objective"),
        ("cmaes_smoke.yaml", {"tpe": {"n_startup_trials": 1, "n_ei_candidates": 1, "multivariate": True}}, "takes no"),
        ("random_search_smoke.yaml", {"blackbox": {"explore_every_days": 0}}, "blackbox.explore_every_days"),
        ("random_search_smoke.yaml", {"blackbox": {"incumbent_min_days": 0}}, "blackbox.incumbent_min_days"),
        ("random_search_smoke.yaml", {"blackbox": {"start_from": "oracle"}}, "blackbox.start_from"),
        ("random_search_smoke.yaml", {"blackbox": {"real_days": 105}}, "multiple of"),
        ("random_search_smoke.yaml", {"sac": read_config(EXPERIMENTS / "sac_protocol.yaml")["sac"]}, "takes no `sac`"),
        ("online_sac_smoke.yaml", {"sac": {"target_entropy": "low"}}, "sac.target_entropy"),
        ("online_sac_smoke.yaml", {"online": {"explore_every_iterations": 0}}, "online.explore_every_iterations"),
        ("cmaes_smoke.yaml", {"blackbox": {"context": "observation"}}, "shows one fixed tariff: use context 'none'"),
        ("cmaes_smoke.yaml", {"blackbox": {"context": "price"}}, "blackbox.context"),
    ],
)
def test_bad_options_fail_in_one_line(name, overrides, field):
    with pytest.raises(ConfigError) as exc:
        load_experiment(EXPERIMENTS / name, overrides)
    assert field in str(exc.value) and "\n" not in str(exc.value)


def test_bad_option_on_the_command_line_exits_2(tmp_path):
    out = subprocess.run(
        [sys.executable, "-m", "rllib_office.cli", "train", str(EXPERIMENTS / "tpe_smoke.yaml"),
         "--out", str(tmp_path / "r"), "--set", "tpe.n_ei_candidates=0"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert out.returncode == 2 and "tpe.n_ei_candidates" in out.stderr and out.stderr.strip().count("\n") == 0
    assert not (tmp_path / "r").exists()


def _exploring_iterations(points: np.ndarray, per: int) -> list[bool]:
    """Per iteration of `per` days, whether its points vary from day to day (the stochastic policy)
    or are one vector every day (the deterministic policy on a fixed-tariff office: equal to float32
    rounding, 6e-7 points, where the policy's batch rows meet different kernels' blocking)."""
    return [bool(np.ptp(points[k : k + per], axis=0).max() > 1e-3) for k in range(0, len(points), per)]


@pytest.mark.slow
def test_sac_explores_only_on_every_kth_iteration(ray_session):
    """explore_every_iterations=2: iterations 0, 2 deploy the stochastic policy (different actions
    each day), iteration 1 the deterministic one (the policy's mean, the same every day); the
    target entropy reaches the learner."""
    from ray.rllib.core import DEFAULT_MODULE_ID

    from rllib_office.orchestration.training.algo_config import algorithm_config

    over = {"online": {"explore_every_iterations": 2, "learning_starts_days": 0, "updates_per_day": 0}}
    exp = load_experiment(EXPERIMENTS / "online_sac_smoke.yaml", {**over, "sac": {"target_entropy": -20.0}})
    algo = algorithm_config(exp).build_algo()
    try:
        assert float(algo.learner_group._learner.target_entropy[DEFAULT_MODULE_ID]) == -20.0
        for _ in range(3):
            algo.train()
        days = algo.day_log.frame()
        per = exp.online.days_per_iteration
        points = np.stack(days["points"])
        assert _exploring_iterations(points, per) == [True, False, True]
        obs = np.asarray(algo.books.target_env().reset(seed=0)[0])
        want = algo.books.target_env().office.points_from_action(algo.policy.deterministic_actions(obs))[0]
        np.testing.assert_allclose(points[per], want, rtol=1e-5)
    finally:
        algo.stop()


def test_cmaes_runs_on_the_real_time_price_office():
    """With a catalogue of day tariffs there is no single TOU vector: the search starts from TOU of
    the catalogue's mean tariff (it failed in setup, 'it has no single tariff_usd_per_kwh')."""
    scenario = load_scenario("officelearn-2021-rtp")
    days = _days("cmaes", {**SHORT["cmaes"], "scenario": "officelearn-2021-rtp"})
    assert len(days) == SHORT["cmaes"]["blackbox"]["real_days"]
    first = np.asarray(days["points"].iloc[0])
    mean_tou = scenario.points_max / 2 * (np.clip(scenario.tariff_catalogue.mean(axis=0), -1, 1) + 1)
    np.testing.assert_allclose(first, mean_tou)  # the first candidate: TOU of the mean tariff


def test_contextual_search_keeps_one_search_per_price_profile():
    """blackbox.context: observation on the rtp office: each profile's days go to its own search,
    whose first candidate is TOU of that profile's tariff; the evaluation deploys each day the
    incumbent of that day's profile."""
    from rllib_office.sim.env import OfficeEnv

    exp = load_experiment(
        EXPERIMENTS / "cmaes_smoke.yaml", {**CONTEXTUAL, "blackbox": {**CONTEXTUAL["blackbox"], "real_days": 200}}
    )
    c = BlackBoxController(exp.blackbox_run())
    for _ in range(200 // exp.blackbox.days_per_iteration):
        c.train()
    days = c.day_log.frame()
    office = OfficeEnv("officelearn-2021-rtp")  # the same draws: the profiles of the run's days, in order
    office.reset(seed=exp.seed)
    profiles = []
    for _ in range(200):
        profiles.append(office.step(np.zeros(10, np.float32))[4]["profile"])
        office.reset()
    scenario = load_scenario("officelearn-2021-rtp")
    catalogue = scenario.tariff_catalogue
    assert len(c.search.searches) == len(set(profiles)) > 10
    by_profile = {k: np.array(profiles) == k for k in set(profiles)}
    for key, search in c.search.searches.items():
        k = next(k for k in set(profiles) if np.array_equal(np.asarray(catalogue[k], np.float32).tobytes(), key))
        assert search.days == by_profile[k].sum()  # told only its own profile's days
        first = np.asarray(days["points"][by_profile[k]].iloc[0])
        tou = scenario.points_max / 2 * (np.clip(np.asarray(catalogue[k], np.float32), -1, 1) + 1)
        np.testing.assert_allclose(first, tou, rtol=1e-6)  # started from TOU of its own tariff
    incumbents = {k: c.search.best_action(np.asarray(catalogue[k], np.float32)) for k in set(profiles)}
    assert len({a.tobytes() for a in incumbents.values()}) == len(incumbents)  # one per profile


def _best_on_a_bowl(kind: str, seed: int, candidates: int, overrides: dict) -> float:
    """The least value a kind's search finds of a known bowl (its minimum 0, away from TOU's
    point) in `candidates` days, each day a new candidate (no commit, no recheck)."""
    from rllib_office.blackbox.search import DaySearch

    over = {**overrides, "seed": seed, "blackbox": {"explore_every_days": 1, "incumbent_min_days": 1}}
    search = DaySearch(load_experiment(EXPERIMENTS / f"{kind}_smoke.yaml", over).blackbox_run())
    centre = 0.6 * np.sin(np.arange(10) + 1.0)
    best = np.inf
    for _ in range(candidates):
        value = float(((search.next_day().action - centre) ** 2).sum())
        search.billed(value)
        best = min(best, value)
    return best


@pytest.mark.parametrize(
    ("kind", "candidates", "overrides", "seeds"),
    [("gp", 25, {"gp": {"n_startup_trials": 5}}, (0, 1)), ("tpe", 60, {"tpe": {"n_startup_trials": 10}}, (0, 1, 2))],
)
@pytest.mark.slow
def test_gp_and_tpe_each_beat_random_search_in_as_many_candidates(kind, candidates, overrides, seeds):
    """GP and TPE are what their names say: on a bowl each finds a clearly lower value than random
    search in the same number of candidates, in every seed (a kind served by random search ties
    it: same seed, same draws). Measured: GP 0.96 / 0.14 against 1.66 / 1.69; TPE 0.23 / 0.84 /
    0.22 against 1.66 / 1.69 / 1.69 (random search never beats TOU's first candidate here)."""
    for seed in seeds:
        model = _best_on_a_bowl(kind, seed, candidates, overrides)
        random = _best_on_a_bowl("random_search", seed, candidates, {})
        assert model < 0.75 * random, (kind, seed, model, random)


def test_an_unknown_black_box_kind_is_refused_not_served_by_random_search():
    from rllib_office.blackbox.search import make_sampler

    run = load_experiment(EXPERIMENTS / "random_search_smoke.yaml").blackbox_run()
    with pytest.raises(ValueError, match="'annealing'"):
        make_sampler(run.model_copy(update={"kind": "annealing"}), None)


def test_dagger_explores_until_sac_itself_has_deployed_the_learning_start_days(ray_session):
    """One exploration rule, in the days SAC deployed (the learning gate's count): DAgger's 100
    TOU-billed data days, in the day table before SAC's first day, do not end the exploring
    warm-up, so with explore_every_iterations=2 iterations 0-2 explore (SAC had deployed 0, 10,
    20 < 30 days), then every other one."""
    from rllib_office.orchestration.training.algo_config import algorithm_config

    over = {"online": {"explore_every_iterations": 2, "learning_starts_days": 30, "updates_per_day": 0}}
    exp = load_experiment(EXPERIMENTS / "dagger_sac_smoke.yaml", over)
    algo = algorithm_config(exp).build_algo()
    try:
        for _ in range(6):
            algo.train()
        data_days = algo.mixer.days_billed_outside_sac
        assert data_days == 100
        points = np.stack(algo.day_log.frame()["points"])[data_days:]
        assert _exploring_iterations(points, exp.online.days_per_iteration) == [True, True, True, False, True, False]
    finally:
        algo.stop()
