"""Sweeps: validated before Ray starts, a smoke sweep of 2 trials and its report, kill and resume."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import own_session
import pandas as pd
import pytest
import yaml

from rllib_office.errors import ConfigError
from rllib_office.orchestration.config.sweep import load_sweep
from rllib_office.orchestration.training.tune_files import read_results

ROOT = Path(__file__).resolve().parents[1]
SHORT = {"online": {"real_days": 100, "learning_starts_days": 50, "eval_every_days": 50}}


def _sweep_file(tmp_path: Path, **fields) -> Path:
    data = {
        "name": "t",
        "experiments": ["online_sac_smoke"],
        "grid": {"seed": [0, 1]},
        "max_concurrent_trials": 1,
        **fields,
    }
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize(
    "fields, named",
    [
        ({"bogus": 1}, "bogus: unknown field"),
        ({"grid": {"sac.bogus": [1]}}, "sac.bogus: unknown field"),
        ({"grid": {"sac.batch_size": [256, -1]}}, "sac.batch_size"),
        ({"grid": {"seed": []}}, "grid.seed"),
        ({"experiments": ["online_sac_smoke", "no_such_experiment"]}, "experiments[1]"),
        ({"max_concurrent_trials": 0}, "max_concurrent_trials"),
        ({"sample": {"sac.actor_lr": {"uniform": [0.1, 0.2], "choice": [1]}}}, "sample.sac.actor_lr"),
        ({"sample": {"sac.actor_lr": {"loguniform": [-1.0, 1e-3]}}}, "sac.actor_lr"),
        ({"pretrain": {"experiment": "online_sac_smoke"}}, "pretrain"),
        ({"pretrain": {"experiment": "pretrain_sac_smoke"}}, "no experiment of the sweep takes `init_from`"),
    ],
)
def test_invalid_sweep_fails_in_one_line_naming_the_field(tmp_path, fields, named):
    with pytest.raises(ConfigError) as exc:
        load_sweep(_sweep_file(tmp_path, **fields))
    msg = str(exc.value)
    assert named in msg and "\n" not in msg, msg
    if named == "experiments[1]":
        assert "no_such_experiment.yaml" in msg and "does not exist" in msg
    if "init_from" in named:  # the way out is named, and it works
        assert "--set pretrain=null" in msg
        assert load_sweep(_sweep_file(tmp_path, **fields), {"pretrain": None}).trials == 2


def test_invalid_sweep_on_the_command_line_exits_2_before_ray(tmp_path):
    out = tmp_path / "out"
    t = time.time()
    r = subprocess.run(
        [sys.executable, "-m", "rllib_office.cli", "sweep", str(_sweep_file(tmp_path, grid={"sac.tau": [2.0]})),
         "--out", str(out)],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert r.returncode == 2 and "sac.tau" in r.stderr and r.stderr.strip().count("\n") == 0, r.stderr
    assert not out.exists() and time.time() - t < 60


def test_grid_counts_trials_and_days(tmp_path):
    s = load_sweep(_sweep_file(tmp_path, grid={"seed": [0, 1, 2], "sac.tau": [0.01, 0.02]}))
    assert s.trials == 6 and s.real_days == 6 * 200  # online_sac_smoke: 200 real days
    exp = s.trial_experiment({"experiment": "online_sac_smoke", "seed": 2, "sac.tau": 0.02}, None)
    assert exp.seed == 2 and exp.sac.tau == 0.02


@pytest.fixture(scope="module")
def smoke_sweep(ray_session, tmp_path_factory) -> Path:
    """The quickstart sweep with a pretraining stage instead of the shipped one, on smoke
    budgets: a pretraining, then Online and Offline-Online SAC fine-tuned from it."""
    from rllib_office.data.generate import generate_dataset
    from rllib_office.orchestration.training.sweep import run_sweep

    base = tmp_path_factory.mktemp("sweep")
    data = generate_dataset("smoke", base / "data", progress=False)
    pretrain = {"dataset": str(data), "epochs": 1, "updates_per_iteration": 5, "checkpoint_every_epochs": 1}
    overrides = {
        "experiments": [
            {"config": "online_sac", "label": "Online SAC"},
            {"config": "offline_online_sac", "label": "Offline-Online SAC"},
        ],
        "overrides": SHORT,
        "grid": {"seed": [3]},
        "pretrain": {"experiment": "pretrain_sac", "overrides": {"name": "pretrain_smoke", "pretrain": pretrain}},
    }
    resolved = load_sweep("quickstart", overrides)
    assert resolved.trials == 2
    run_sweep(resolved, base / "exp", progress=False)
    return base / "exp"


@pytest.mark.slow
def test_smoke_sweep_runs_two_trials_with_their_tables(smoke_sweep):
    from ray.tune import ExperimentAnalysis

    trials = json.loads((smoke_sweep / "trials.json").read_text())
    assert len(trials) == 2 and {t["status"] for t in trials} == {"finished"}
    assert {t["label"] for t in trials} == {"Online SAC", "Offline-Online SAC"}
    for t in trials:
        d = smoke_sweep / t["trial"]
        days = pd.read_parquet(d / "days.parquet")
        summary = json.loads((d / "summary.json").read_text())
        assert days["day"].tolist() == list(range(100)) and summary["real_days"] == 100 and summary["seed"] == 3
        assert t["node_id"] and (summary["simulated_days"] > 0) == (t["label"] == "Offline-Online SAC")
    # Tune's own reader sees one experiment with both trials.
    assert len(ExperimentAnalysis(str(smoke_sweep)).trials) == 2
    # Its result files, and no TensorBoard events unless asked (rllib_office.orchestration.training.loggers).
    assert len(list(smoke_sweep.rglob("result.json"))) >= 2
    assert not list(smoke_sweep.rglob("events.out.tfevents*"))


@pytest.mark.slow
def test_report_of_the_smoke_sweep_equals_the_runs_tables(smoke_sweep):
    from rllib_office.orchestration.report.build import build_report
    from rllib_office.sim.scenario import load_scenario

    out = build_report(smoke_sweep)
    assert (out / "cost_vs_real_days.png").stat().st_size > 10_000 and (out / "policy_vs_real_days.png").exists()
    md = (out / "results.md").read_text()
    numbers = json.loads((out / "results.json").read_text())
    scenario = load_scenario("officelearn-2021")
    for t in json.loads((smoke_sweep / "trials.json").read_text()):
        d = smoke_sweep / t["trial"]
        summary = json.loads((d / "summary.json").read_text())
        cost = pd.read_parquet(d / "days.parquet")["cost_usd"].to_numpy()
        w = summary["window_days"]
        converged = scenario.business_days_per_year * cost[-w:].mean() + scenario.social_game_usd_per_year
        got = numbers["groups"][t["group"]]
        assert got["converged_usd_per_year"]["mean"] == pytest.approx(converged)
        assert got["converged_usd_per_year"]["mean"] == pytest.approx(summary["final_usd_per_year"])
        assert got["cumulative_regret_usd"]["mean"] == pytest.approx(summary["regret_usd"])
        assert got["real_days"]["mean"] == len(cost) and got["simulated_days"]["mean"] == summary["simulated_days"]
        assert got["usd_per_year_at_1000"]["mean"] is None  # a 100-day run has no cost at 1000 days
        row = next(line for line in md.splitlines() if line.startswith(f"| {t['group']} |"))
        assert f"{converged:,.0f}" in row and f"{summary['simulated_days']:,}" in row
    assert "source: officelearn-2021" in md and "the paper reports" in md
    assert np.isfinite(numbers["groups"]["Online SAC"]["co2_kg_per_year"]["mean"])
    assert numbers["scenario"] == "officelearn-2021" and numbers["source"] == "officelearn-2021"
    assert numbers["baselines"]["tou"]["usd_per_year"] == pytest.approx(28_970, abs=1)
    assert numbers["window_days"] == 100 and "## What this run shows" in md


def _rows(trial_dir: Path) -> list[dict]:
    return read_results(trial_dir / "result.json")  # a killed trial's last line may be torn


@pytest.mark.slow
def test_killed_sweep_resumes_with_every_trial_complete_and_none_run_twice(tmp_path):
    days, every = 400, 3  # trial 2 runs 40 iterations, restorable from the 6th: the poll sees it mid-run
    sweep = _sweep_file(
        tmp_path,
        overrides={
            "online": {
                "real_days": days,
                "checkpoint_every_iterations": every,
                "checkpoints_to_keep": own_session.KEEP_ALL,
            }
        },
    )
    out = tmp_path / "exp"
    cmd = [sys.executable, "-m", "rllib_office.cli", "sweep", str(sweep), "--out", str(out), "--num-cpus", "2"]
    env = {**os.environ, "RAY_ADDRESS": "", "TUNE_GLOBAL_CHECKPOINT_S": "1"}  # Tune's state: every second
    first = own_session.start(cmd, env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)

    def ready(saved: list[dict]) -> bool:  # Tune's saved state: one trial over, one restorable mid-run
        return any(t["status"] == "TERMINATED" for t in saved) and any(own_session.restorable(t, every) for t in saved)

    try:
        deadline, saved = time.time() + 300, []
        while not ready(saved) and time.time() < deadline and first.poll() is None:
            time.sleep(0.5)
            saved = own_session.saved_trials(out)
        assert first.poll() is None and ready(saved), f"the sweep ended or stalled before the kill; Tune saved {saved}"
    finally:
        own_session.kill(first)  # its session only: never pytest's own process group
    finished_before = {t.name: len(_rows(t)) for t in out.glob("SweepTrial_*") if any(r["done"] for r in _rows(t))}

    again = own_session.run(cmd, env, timeout=60)
    assert again.returncode == 2 and "--resume" in again.stderr  # never silently overwritten
    second = own_session.run([*cmd, "--resume"], env, timeout=400)
    assert second.returncode == 0, second.stderr[-3000:]
    # The resumed bar starts where the sweep stands: the finished trial's days are counted.
    first_shown = re.search(r"real days\):.*? (\d+)/(\d+) ", second.stderr + second.stdout)
    assert first_shown and int(first_shown[1]) >= days and int(first_shown[2]) == 2 * days, first_shown

    trials = json.loads((out / "trials.json").read_text())
    assert len(trials) == 2 and all(t["status"] == "finished" for t in trials)
    for t in trials:
        d = out / t["trial"]
        rows = _rows(d)
        assert [r["training_iteration"] for r in rows].count(1) == 1  # never restarted from scratch
        assert pd.read_parquet(d / "days.parquet")["day"].tolist() == list(range(days))
        if t["trial"] in finished_before:
            assert len(rows) == finished_before[t["trial"]]  # a finished trial is not run again
        else:  # Tune says the interrupted one was restored from its checkpoint (not rerun from day 0)
            assert any(r["iterations_since_restore"] < r["training_iteration"] for r in rows), t["trial"]
        assert all(r["real_days"] == 10 * r["training_iteration"] for r in rows)  # the algorithm's state too
    assert len(finished_before) == 1


@pytest.mark.slow
def test_exported_tables_regenerate_the_same_report(smoke_sweep, tmp_path):
    """`rllib-office export` keeps what the report reads and no checkpoint; the report of the copy
    is the report of the sweep, to the character."""
    from rllib_office.orchestration.report.build import build_report
    from rllib_office.orchestration.report.export import export_tables

    original = (build_report(smoke_sweep) / "results.md").read_text()
    dest = tmp_path / "kept"
    export_tables(smoke_sweep, dest)
    assert not list(dest.rglob("checkpoint_*")) and not list(dest.rglob("*.pkl"))
    assert (build_report(dest) / "results.md").read_text() == original
