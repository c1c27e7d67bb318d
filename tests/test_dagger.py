"""DAgger SAC under Ray on 2 CPUs: the schedule's day counts, exactly; resume; the three variants.

Each iteration's counts are read from Tune's per-iteration results (the trial's result.json),
and set against Alg. 1's recursion computed here from the config: M_1 = initial_ratio,
M_{i+1} = decay M_i, floor(M_i) x T planning days for the T real days of blending iteration i.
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

from rllib_office.errors import ConfigError
from rllib_office.orchestration.config.experiment import Experiment, load_experiment
from rllib_office.orchestration.training.train import run_experiment
from rllib_office.orchestration.training.tune_files import read_results
from rllib_office.planning.model import load_planning_model
from rllib_office.rl.mixing import PLANNING_DIR
from rllib_office.sim.baselines import tou_points
from rllib_office.sim.scenario import load_scenario

EXPERIMENTS = Path(__file__).resolve().parents[1] / "tune_configs" / "experiments"


def _results(run: Path) -> list[dict]:
    """Tune's results, one per training iteration (both sessions of a resumed run, in order)."""
    (path,) = run.glob("tune/*/*/result.json")
    return read_results(path)  # a line torn by a SIGKILL is left out (rllib_office.orchestration.training.tune_files)


def _planning_after(exp: Experiment, blending_iterations: int) -> int:
    """Planning days after that many blending iterations, by Alg. 1's recursion."""
    m, total = exp.planning.initial_ratio, 0
    for _ in range(blending_iterations):
        total += math.floor(m) * exp.online.days_per_iteration
        m *= exp.planning.decay
    return total


@pytest.fixture(scope="module")
def dagger_run(ray_session, tmp_path_factory) -> tuple[Experiment, Path, dict]:
    exp = load_experiment(EXPERIMENTS / "dagger_sac_smoke.yaml")
    out = tmp_path_factory.mktemp("dagger") / "run"
    return exp, out, run_experiment(exp, out, progress=False)


@pytest.mark.slow
def test_dagger_samples_exactly_the_schedules_days(dagger_run):
    exp, run, summary = dagger_run
    data_days, per = exp.planning_model_config().data_days, exp.online.days_per_iteration
    results = _results(run)
    assert len(results) == (exp.online.real_days - data_days) // per
    for k, r in enumerate(results, start=1):  # blending from the first iteration: the data came first
        assert r["real_days"] == data_days + k * per
        assert r["planning_days"] == _planning_after(exp, k) == r["simulated_days"]
    planning = _planning_after(exp, len(results))
    assert (summary["real_days"], summary["planning_days"], summary["simulated_days"]) == (
        exp.online.real_days,
        planning,
        planning,
    )
    # The planning model's data days are real days billed as TOU, in the day table first.
    days = pd.read_parquet(run / "days.parquet")
    assert days["day"].tolist() == list(range(exp.online.real_days))
    scenario = load_scenario(exp.scenario)
    np.testing.assert_allclose(np.stack(days["points"][:data_days]), np.tile(tou_points(scenario), (data_days, 1)))
    assert days["cost_usd"][:data_days].to_numpy() == pytest.approx(summary["tou_usd_per_day"])
    assert not np.allclose(np.stack(days["points"][data_days:]), tou_points(scenario))  # then SAC deploys
    model = load_planning_model(run / PLANNING_DIR)  # copied from the final checkpoint
    assert model.config == exp.planning_model_config()
    assert summary["planning_model"]["heldout"] == model.report["heldout"]
    assert summary["planning_model"]["data_days"] == data_days


@pytest.mark.slow
def test_two_stage_blends_from_its_own_data_days(ray_session, tmp_path):
    exp = load_experiment(EXPERIMENTS / "two_stage_dagger_sac_smoke.yaml", {"online": {"real_days": 120}})
    summary = run_experiment(exp, tmp_path / "run", progress=False)
    data_days, per = exp.planning_model_config().data_days, exp.online.days_per_iteration
    results = _results(tmp_path / "run")
    for k, r in enumerate(results, start=1):
        assert r["real_days"] == k * per
        blended = max(0, k - data_days // per)  # the model is fit once the first data_days are in
        assert r["planning_days"] == _planning_after(exp, blended)
    assert summary["planning_days"] == _planning_after(exp, (exp.online.real_days - data_days) // per) > 0
    days = pd.read_parquet(tmp_path / "run" / "days.parquet")
    assert days["day"].tolist() == list(range(exp.online.real_days))
    assert not np.allclose(np.stack(days["points"][:data_days]), tou_points(load_scenario(exp.scenario)))


@pytest.mark.slow
def test_offline_dagger_starts_from_given_weights(dagger_run, tmp_path):
    _, weights_run, weights_summary = dagger_run  # any finished run's final weights serve as "pretrained"
    exp = load_experiment(
        EXPERIMENTS / "offline_dagger_sac_smoke.yaml", {"init_from": str(weights_run), "online": {"real_days": 120}}
    )
    summary = run_experiment(exp, tmp_path / "run", progress=False)
    planning = _planning_after(exp, len(_results(tmp_path / "run")))
    assert summary["real_days"] == exp.online.real_days and summary["planning_days"] == planning
    assert summary["simulated_days_pretraining"] == weights_summary["simulated_days"]
    assert summary["simulated_days"] == planning + weights_summary["simulated_days"]


@pytest.mark.slow
def test_resume_after_kill_continues_the_schedule(dagger_run, tmp_path):
    """`rllib-office train` of the smoke, killed (SIGKILL) after its second checkpoint and run
    again: restored, it goes on with the schedule and deploys the uninterrupted run's days (the
    module's run of the same config and seed), day for day: the same points, the same bills."""
    exp, whole, _ = dagger_run
    run = tmp_path / "run"
    cmd = [sys.executable, "-m", "rllib_office.cli", "train", str(EXPERIMENTS / "dagger_sac_smoke.yaml"),
           "--out", str(run), "--num-cpus", "2", "--set", "online.checkpoint_every_iterations=1",
           "--set", f"online.checkpoints_to_keep={own_session.KEEP_ALL}"]  # fmt: skip
    env = {**os.environ, "RAY_ADDRESS": "", "TUNE_GLOBAL_CHECKPOINT_S": "1"}  # Tune's state: every second
    own_session.kill_once_restorable(cmd, env, run, checkpoint_every=1)
    assert not (run / "summary.json").exists()
    second = own_session.run(cmd, env, timeout=600)
    assert second.returncode == 0, second.stderr[-2000:]
    results = _results(run)
    resumed = [r for r in results if r["iterations_since_restore"] < r["training_iteration"]]
    assert resumed, "the second session started from day 0, not from a checkpoint"
    for r in results:  # ... and went on with the schedule where the checkpoint had it
        assert r["planning_days"] == _planning_after(exp, r["training_iteration"])
    summary = json.loads((run / "summary.json").read_text())
    assert summary["planning_days"] == _planning_after(exp, results[-1]["training_iteration"])
    assert pd.read_parquet(run / "days.parquet")["day"].tolist() == list(range(exp.online.real_days))
    own_session.assert_the_uninterrupted_days(run, whole)


@pytest.mark.parametrize(
    "name, overrides, field",
    [
        ("dagger_sac_smoke.yaml", {"planning": {"bogus": 1}}, "planning.bogus: unknown field"),
        ("dagger_sac_smoke.yaml", {"planning": {"decay": 1.5}}, "planning.decay"),
        ("dagger_sac_smoke.yaml", {"planning": {"model_overrides": {"lr": 0}}}, "lr"),
        ("dagger_sac_smoke.yaml", {"planning": {"model_overrides": {"data_days": 105}}}, "multiple of"),
        ("two_stage_dagger_sac_smoke.yaml", {"online": {"real_days": 100}}, "must be below online.real_days"),
        ("online_sac_smoke.yaml", {"planning": {"model": "m", "initial_ratio": 1, "decay": 1}}, "takes no"),
        ("dagger_sac_smoke.yaml", {"planning": {"model": "no_such_model"}}, "does not exist"),
    ],
)
def test_bad_dagger_config_fails_in_one_line_before_ray(name, overrides, field):
    with pytest.raises(ConfigError) as exc:
        load_experiment(EXPERIMENTS / name, overrides)
    assert field in str(exc.value) and "\n" not in str(exc.value)


@pytest.mark.slow
def test_warm_up_counts_the_real_days_sac_deployed_only(dagger_run):
    """Learning starts once SAC itself has deployed `learning_starts_days` real days, as Online
    SAC does: neither the planning days in the buffer nor the data days billed as TOU count."""
    exp, run, _ = dagger_run
    data_days, per = exp.planning_model_config().data_days, exp.online.days_per_iteration
    trained = [bool(r.get("learners", {}).get("default_policy")) for r in _results(run)]
    first = trained.index(True) + 1  # the first iteration (1-based) with a learner update
    assert first * per == exp.online.learning_starts_days, (first, data_days)
    assert all(trained[first - 1 :])


@pytest.mark.slow
def test_data_days_are_accounted_as_billed_and_as_they_really_cost(dagger_run):
    """DAgger's random data days are billed as TOU in the day table (the paper's assumption); the
    summary also carries what their random points really cost on the target office."""
    from rllib_office.planning.fit import data_days
    from rllib_office.sim.office import Office

    exp, _, summary = dagger_run
    account = summary["data_days_account"]
    n = exp.planning_model_config().data_days
    assert account["data_days"] == n
    assert account["data_days_billed_usd"] == pytest.approx(n * summary["tou_usd_per_day"])
    office = Office(load_scenario(exp.scenario))
    points, _ = data_days(exp.planning_model_config(), office)
    real = office.evaluate(points).cost_usd  # the simulator's bill of those very points
    assert account["data_days_real_usd"] == pytest.approx(real.sum())
    assert account["data_days_real_usd"] > account["data_days_billed_usd"]  # random points cost more than TOU
