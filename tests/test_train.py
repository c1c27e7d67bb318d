"""SAC runs under Ray on 2 CPUs: smoke runs of each trainer, their tables, weights, resume."""

from __future__ import annotations

import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import own_session
import pandas as pd
import pytest
import torch

from rllib_office.control.tables import DAY_COLUMNS
from rllib_office.errors import ConfigError
from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.orchestration.training.resolve import resolve
from rllib_office.orchestration.training.train import run_experiment
from rllib_office.orchestration.training.tune_files import read_results
from rllib_office.sim.env import OfficeEnv

EXPERIMENTS = Path(__file__).resolve().parents[1] / "tune_configs" / "experiments"
SUMMARY_KEYS = {
    "real_days",
    "simulated_days",
    "data_cost_days",
    "window_days",
    "final_usd_per_year",
    "best_usd_per_year",
    "regret_usd",
    "final_regret_usd_per_year",
    "final_co2_kg_per_year",
    "eval_final_usd_per_year",
    "checkpoint",
}


@pytest.fixture(scope="session")
def smoke_dataset(ray_session, tmp_path_factory) -> Path:
    from rllib_office.data.generate import generate_dataset

    return generate_dataset("smoke", tmp_path_factory.mktemp("data") / "smoke", progress=False)


@pytest.fixture(scope="session")
def pretrained(ray_session, smoke_dataset, tmp_path_factory) -> tuple[Path, dict]:
    exp = load_experiment(EXPERIMENTS / "pretrain_sac_smoke.yaml", {"pretrain": {"dataset": str(smoke_dataset)}})
    out = tmp_path_factory.mktemp("runs") / "pretrain"
    return out, run_experiment(exp, out, progress=False)


@pytest.mark.slow
def test_online_smoke_writes_tables_and_summary(ray_session, tmp_path):
    exp = load_experiment(EXPERIMENTS / "online_sac_smoke.yaml")
    summary = run_experiment(exp, tmp_path / "run", progress=False)
    days = pd.read_parquet(tmp_path / "run" / "days.parquet")
    evals = pd.read_parquet(tmp_path / "run" / "evals.parquet")
    assert tuple(days.columns) == DAY_COLUMNS and tuple(evals.columns) == DAY_COLUMNS
    assert days["day"].tolist() == list(range(exp.online.real_days))
    assert summary["real_days"] == exp.online.real_days and summary["simulated_days"] == 0
    assert SUMMARY_KEYS <= set(summary)
    # Evaluations are never data: every eval row sits at a real-day count the table reached.
    assert evals["day"].max() == exp.online.real_days and len(evals) >= exp.online.real_days // 50
    # The table's figures are the env's: recompute one deployed day from its points.
    env = OfficeEnv(exp.scenario)
    row = days.iloc[-1]
    out = env.office.evaluate(np.asarray(row["points"])[None])
    assert row["cost_usd"] == pytest.approx(out.cost_usd[0]) and row["reward"] == pytest.approx(out.reward[0])
    assert json.loads((tmp_path / "run" / "summary.json").read_text())["real_days"] == exp.online.real_days
    # Tune's result files, and no TensorBoard events unless asked (docs/speed.md: they cost wall time).
    assert [f.name for f in (tmp_path / "run").rglob("result.json")] == ["result.json"]
    assert len(list((tmp_path / "run").rglob("progress.csv"))) == 1
    assert not list((tmp_path / "run").rglob("events.out.tfevents*"))


@pytest.mark.slow
def test_tensorboard_events_are_written_when_asked(ray_session, tmp_path):
    exp = load_experiment(EXPERIMENTS / "online_sac_smoke.yaml")
    run_experiment(exp, tmp_path / "run", progress=False, tensorboard=True)
    (events,) = (tmp_path / "run").rglob("events.out.tfevents*")
    assert events.stat().st_size > 0
    assert len(list((tmp_path / "run").rglob("result.json"))) == 1


@pytest.mark.slow
def test_pretrain_smoke_counts_simulated_days_and_keeps_checkpoints(pretrained):
    out, summary = pretrained
    exp = load_experiment(EXPERIMENTS / "pretrain_sac_smoke.yaml", {"pretrain": {"dataset": summary_dataset(out)}})
    p = exp.pretrain
    assert summary["real_days"] == 0
    rows = resolve(exp).dataset_rows
    assert (
        summary["simulated_days"]
        == p.iterations(exp.sac.batch_size, rows) * p.updates_per_iteration * exp.sac.batch_size
    )
    assert len(summary["checkpoints"]) >= 2  # one per epoch at least: the ablation fine-tunes them
    assert len(pd.read_parquet(out / "days.parquet")) == 0  # pretraining deploys no real day


def summary_dataset(run_dir: Path) -> str:
    return json.loads((run_dir / "experiment.json").read_text())["pretrain"]["dataset"]


@pytest.mark.slow
def test_an_interrupted_pretraining_restores_from_its_checkpoint(pretrained):
    """Tune resumes a killed pretraining through Algorithm.restore_from_path, which in RLlib 2.60
    syncs weights to env runners an offline algorithm does not have (it failed so, 'NoneType'
    object has no attribute 'sync_weights'); the suite's SAC restores without them."""
    from rllib_office.orchestration.training.algo_config import algorithm_config
    from rllib_office.orchestration.training.resolve import final_checkpoint

    out, summary = pretrained
    exp = load_experiment(EXPERIMENTS / "pretrain_sac_smoke.yaml", {"pretrain": {"dataset": summary_dataset(out)}})
    algo = algorithm_config(exp).build_algo()
    try:
        assert algo.env_runner_group is None  # offline: nothing to sync
        algo.restore_from_path(final_checkpoint(out))
        assert algo.books.simulated_days == summary["simulated_days"]  # the run's own state came back
        algo.train()  # and it trains on from there
        assert algo.books.simulated_days > summary["simulated_days"]
    finally:
        algo.stop()


def _train_in_process(exp, iterations: int, restore: Path | None = None, save: Path | None = None) -> tuple[dict, dict]:
    """Build the experiment's algorithm (restored from `restore`), train `iterations`, save to
    `save`; its weights and day table. One at a time: a build seeds the process's torch stream."""
    from rllib_office.orchestration.training.algo_config import algorithm_config

    algo = algorithm_config(exp).build_algo()
    try:
        if restore is not None:
            algo.restore_from_path(restore)
        for _ in range(iterations):
            algo.train()
        if save is not None:
            algo.save_to_path(save)
        return {k: v.clone() for k, v in algo.policy.module.state_dict().items()}, algo.day_log.get_state()
    finally:
        algo.stop()


@pytest.mark.slow
def test_a_resumed_pretraining_learns_what_an_uninterrupted_one_does(smoke_dataset, tmp_path):
    """Saved after 2 iterations and restored into a fresh algorithm, a pretraining's next 2
    iterations end at the same weights, bit for bit, as 4 uninterrupted ones: torch's stream (the
    loss's action samples) and the offline sampler's are in the checkpoint (RLlib keeps neither;
    a resumed pretraining had been another run)."""
    exp = load_experiment(EXPERIMENTS / "pretrain_sac_smoke.yaml", {"pretrain": {"dataset": str(smoke_dataset)}})
    want, _ = _train_in_process(exp, 4)
    _train_in_process(exp, 2, save=tmp_path / "ck")
    got, _ = _train_in_process(exp, 2, restore=tmp_path / "ck")
    assert all(torch.equal(want[k], got[k]) for k in want), "the resumed pretraining drew other samples"


@pytest.mark.slow
def test_a_resumed_online_run_deploys_and_learns_what_an_uninterrupted_one_does(tmp_path):
    """Saved after 3 iterations and restored into a fresh algorithm, an Online SAC run on the noisy
    office deploys the same points, bills the same noisy days and ends at the same weights, bit
    for bit, as 6 uninterrupted iterations. RLlib rebuilds the env runner on restore: its envs'
    generators (the workers' noise) and the exploring draw an uninterrupted runner makes before
    its autoreset are kept by rl/runner_continuity.py (a resumed run had deployed other days)."""
    exp = load_experiment(
        EXPERIMENTS / "online_sac_smoke.yaml",
        {"scenario": "officelearn-2021-noisy", "online": {"learning_starts_days": 20}},
    )
    want, want_days = _train_in_process(exp, 6)
    _train_in_process(exp, 3, save=tmp_path / "ck")
    got, got_days = _train_in_process(exp, 3, restore=tmp_path / "ck")
    assert len(got_days["day"]) == len(want_days["day"]) == 6 * exp.online.days_per_iteration
    np.testing.assert_array_equal(got_days["points"], want_days["points"], "the resumed run explored otherwise")
    np.testing.assert_array_equal(got_days["cost_usd"], want_days["cost_usd"], "the resumed run billed other days")
    assert all(torch.equal(want[k], got[k]) for k in want), "the resumed run learned otherwise"


@pytest.mark.slow
def test_offline_online_smoke_starts_from_pretraining(pretrained, tmp_path, monkeypatch):
    """init_from as a user types it, relative to where the command runs (the shipped configs say
    `results/pretrain_sac`): the Tune trial, which runs in a working folder of its own, finds it."""
    pre_dir, pre = pretrained
    monkeypatch.chdir(pre_dir.parent)
    exp = load_experiment(EXPERIMENTS / "offline_online_sac_smoke.yaml", {"init_from": pre_dir.name})
    assert exp.init_from == str(pre_dir.resolve())
    summary = run_experiment(exp, tmp_path / "run", progress=False)
    assert summary["real_days"] == exp.online.real_days
    assert summary["simulated_days"] == pre["simulated_days"] == summary["simulated_days_pretraining"]
    assert len(pd.read_parquet(tmp_path / "run" / "days.parquet")) == exp.online.real_days


@pytest.mark.slow
def test_balanced_replay_draws_its_share_of_every_batch_from_the_pretrainings_dataset(pretrained):
    """online.offline_fraction: the dataset named by init_from's experiment.json is read into a
    second buffer; each minibatch takes its share from it, and a checkpoint restores its draws."""
    from ray.rllib.core.columns import Columns

    from rllib_office.orchestration.training.algo_config import algorithm_config
    from rllib_office.rl.offline_input import read_transitions

    pre_dir, pre = pretrained
    over = {"init_from": str(pre_dir), "online": {"offline_fraction": 0.25}}
    exp = load_experiment(EXPERIMENTS / "offline_online_sac_smoke.yaml", over)
    dataset = read_transitions(summary_dataset(pre_dir))
    replay = resolve(exp).replay_dataset  # found before Ray starts, as a run does
    algo = algorithm_config(exp, init_weights=pre["checkpoint"], replay_dataset=replay).build_algo()
    try:
        assert len(algo.input.offline) == len(dataset[Columns.REWARDS])
        while algo.books.real_days < exp.online.learning_starts_days + exp.online.days_per_iteration:
            algo.train()  # updates ran on blended batches
        real = {a.tobytes() for a in algo.local_replay_buffer.in_order()[Columns.ACTIONS]}
        offline = {a.tobytes() for a in dataset[Columns.ACTIONS]}
        state = algo.get_state()
        b = exp.sac.batch_size
        rows = algo.input.sample(3, b)[Columns.ACTIONS]
        from_offline = np.array([a.tobytes() in offline for a in rows]).reshape(3, b)
        assert all(a.tobytes() in real or a.tobytes() in offline for a in rows)
        assert (from_offline.sum(axis=1) == round(0.25 * b)).all()  # every minibatch, its share
        algo.set_state(state)  # the offline draws resume where the checkpoint left them
        np.testing.assert_array_equal(algo.input.sample(3, b)[Columns.ACTIONS], rows)
    finally:
        algo.stop()
    plain = load_experiment(EXPERIMENTS / "offline_online_sac_smoke.yaml", {"init_from": str(pre_dir)})
    assert algorithm_config(plain).offline_replay is None  # 0 (the default): real days only, no dataset read


@pytest.mark.slow
def test_a_relative_dataset_folder_is_stored_absolute_and_old_runs_still_find_theirs(pretrained, tmp_path, monkeypatch):
    """Tune runs a trial in its own working folder, where a relative dataset path names nothing:
    a pretraining stores its dataset folder absolute; a run stored before that is resolved
    against the folders above it (one of which it ran from)."""
    from rllib_office.orchestration.config.experiment import PretrainSchedule
    from rllib_office.orchestration.training.resolve import replay_dataset

    monkeypatch.chdir(tmp_path)
    fields = {"epochs": 1, "updates_per_iteration": 1, "checkpoint_every_epochs": 1}
    assert PretrainSchedule(dataset="rel/data", **fields).dataset == str(tmp_path / "rel" / "data")
    assert PretrainSchedule(dataset="smoke", **fields).dataset == "smoke"  # a name stays a name
    assert PretrainSchedule(dataset="s3://b/data", **fields).dataset == "s3://b/data"

    pre_dir, _ = pretrained
    saved = json.loads((pre_dir / "experiment.json").read_text())
    (tmp_path / "data").symlink_to(Path(saved["pretrain"]["dataset"]))
    old = tmp_path / "results" / "old_pretrain"
    old.mkdir(parents=True)
    saved["pretrain"]["dataset"] = "data"  # as a run from tmp_path stored it before
    (old / "experiment.json").write_text(json.dumps(saved))
    monkeypatch.chdir(old.parent)  # somewhere else, as a trial's working folder is
    exp = load_experiment(
        EXPERIMENTS / "offline_online_sac_smoke.yaml", {"init_from": str(pre_dir), "online": {"offline_fraction": 0.5}}
    )
    assert Path(replay_dataset(exp.model_copy(update={"init_from": str(old)}))) == (tmp_path / "data").resolve()


@pytest.mark.slow
def test_pretrained_weights_really_arrive(pretrained):
    from ray.rllib.core.columns import Columns
    from ray.rllib.core.rl_module.rl_module import RLModule

    from rllib_office.orchestration.training.algo_config import algorithm_config
    from rllib_office.rl.initial_weights import MODULE_COMPONENT

    pre_dir, pre = pretrained
    exp = load_experiment(EXPERIMENTS / "offline_online_sac_smoke.yaml", {"init_from": str(pre_dir)})
    ckpt = Path(pre["checkpoint"])
    algo = algorithm_config(exp, init_weights=str(ckpt)).build_algo()
    try:
        obs, _ = OfficeEnv(exp.scenario).reset(seed=0)
        pretrained_module = RLModule.from_checkpoint(ckpt / MODULE_COMPONENT / "default_policy")
        batch = {Columns.OBS: torch.as_tensor(obs[None])}
        with torch.no_grad():
            want = pretrained_module.forward_inference(batch)[Columns.ACTION_DIST_INPUTS]
            deployed = algo.env_runner.module.forward_inference(batch)[Columns.ACTION_DIST_INPUTS]
        torch.testing.assert_close(deployed, want)  # the policy that acts on real day 0
        dist = pretrained_module.get_inference_action_dist_cls().from_logits(want)
        np.testing.assert_allclose(
            algo.policy.deterministic_actions(obs), dist.to_deterministic().sample().numpy(), rtol=1e-6
        )
        # And a fresh module would not have matched.
        fresh = algorithm_config(exp).build_algo()
        try:
            with torch.no_grad():
                other = fresh.env_runner.module.forward_inference(batch)[Columns.ACTION_DIST_INPUTS]
            assert not torch.allclose(other, want)
        finally:
            fresh.stop()
    finally:
        algo.stop()


@pytest.mark.slow
def test_resume_after_kill_has_no_gap_and_no_duplicate(tmp_path):
    run = tmp_path / "run"
    cmd = [
        sys.executable,
        "-m",
        "rllib_office.cli",
        "train",
        str(EXPERIMENTS / "online_sac_smoke.yaml"),
        "--out",
        str(run),
        "--num-cpus",
        "2",
        "--set",
        "online.real_days=200",
        "--set",
        "online.checkpoint_every_iterations=2",
        "--set",
        f"online.checkpoints_to_keep={own_session.KEEP_ALL}",
    ]
    env = {**os.environ, "RAY_ADDRESS": "", "TUNE_GLOBAL_CHECKPOINT_S": "1"}  # Tune's state: every second
    own_session.kill_once_restorable(cmd, env, run, checkpoint_every=2)
    assert not (run / "summary.json").exists()
    second = own_session.run(cmd, env, timeout=600)
    assert second.returncode == 0, second.stderr[-2000:]
    days = pd.read_parquet(run / "days.parquet")
    assert days["day"].tolist() == list(range(200))
    assert json.loads((run / "summary.json").read_text())["real_days"] == 200
    # A restart from day 0 would give the same table: Tune must say the second session restored.
    (results,) = run.glob("tune/*/*/result.json")
    rows = read_results(results)
    assert any(r["iterations_since_restore"] < r["training_iteration"] for r in rows), "not restored"
    # ... and the algorithm's own state came back with Tune's counters: 10 real days per iteration.
    assert all(r["real_days"] == 10 * r["training_iteration"] for r in rows) and rows[-1]["real_days"] == 200
    # ... and it went on as the uninterrupted run does, to the day (the same points, the same bills).
    exp = load_experiment(EXPERIMENTS / "online_sac_smoke.yaml", {"online": {"real_days": 200}})
    run_experiment(exp, tmp_path / "whole", progress=False)
    whole = pd.read_parquet(tmp_path / "whole" / "days.parquet")
    same = [np.array_equal(a, b) for a, b in zip(days["points"], whole["points"], strict=True)]
    assert all(same), f"the resumed run deployed other points from day {same.index(False)} on"
    assert days["cost_usd"].tolist() == whole["cost_usd"].tolist()


@pytest.mark.parametrize(
    "overrides, field",
    [
        ({"sac": {"bogus": 1}}, "sac.bogus: unknown field"),
        ({"online": {"real_dayz": 400}}, "online.real_dayz: unknown field; did you mean 'real_days'? allowed: "),
        ({"sac": {"batch_size": -256}}, "sac.batch_size"),
        ({"online": {"real_days": 205}}, "multiple of"),
    ],
)
def test_bad_config_fails_in_one_line_before_ray(overrides, field):
    name = "pretrain_sac_smoke.yaml" if "pretrain" in overrides else "online_sac_smoke.yaml"
    with pytest.raises(ConfigError) as exc:
        load_experiment(EXPERIMENTS / name, overrides)
    assert field in str(exc.value) and "\n" not in str(exc.value)


@pytest.mark.parametrize("overrides, field", [({"pretrain": {"dataset": "/nonexistent/dataset"}}, "pretrain.dataset")])
def test_a_missing_dataset_fails_in_one_line_before_ray(overrides, field):
    """(Moved from the table above: the schema checks values; the dataset is looked up by the one
    resolution step a run takes before Ray starts.)"""
    name = "pretrain_sac_smoke.yaml" if "pretrain" in overrides else "online_sac_smoke.yaml"
    with pytest.raises(ConfigError) as exc:
        resolve(load_experiment(EXPERIMENTS / name, overrides))
    assert field in str(exc.value) and "\n" not in str(exc.value)


def test_an_experiment_reads_its_office_once_and_a_copy_naming_another_reads_that(monkeypatch):
    """The scenario is resolved at the edge: validating, checking and using an experiment read
    its scenario file once (the summary and the black-box searches use the same Scenario)."""
    from rllib_office.sim import scenario as sc

    reads = []
    real = sc.load_scenario
    monkeypatch.setattr(sc, "load_scenario", lambda *a, **k: reads.append(a) or real(*a, **k))
    exp = load_experiment("reverse_dagger_sac_smoke")  # its checks ask for the office's tariffs
    assert exp.office is exp.office and exp.office.name == "officelearn-2021" and len(reads) == 1
    assert exp.model_copy(update={"seed": 3}).office is exp.office and len(reads) == 1
    noisy = exp.model_copy(update={"scenario": "officelearn-2021-noisy"})
    assert noisy.office.name == "officelearn-2021-noisy" and len(reads) == 2


def test_bad_config_on_the_command_line_exits_2_without_starting_ray(tmp_path):
    t = time.time()
    out = subprocess.run(
        [sys.executable, "-m", "rllib_office.cli", "train", str(EXPERIMENTS / "online_sac_smoke.yaml"),
         "--out", str(tmp_path / "r"), "--set", "sac.batch_size=-1"],
        capture_output=True, text=True, timeout=120,
    )  # fmt: skip
    assert out.returncode == 2
    assert "sac.batch_size" in out.stderr and out.stderr.strip().count("\n") == 0
    assert not (tmp_path / "r").exists()  # nothing was started, nothing written
    assert time.time() - t < 60


def test_a_pretrained_bundle_starts_the_same_fine_tuning_as_its_checkpoint(pretrained, tmp_path):
    """The weights kept as safetensors (rllib_office.pretrained.bundle) are the checkpoint's: the
    same fine-tuning from either deploys the same days; a changed byte is refused in one line,
    before Ray, naming the field and the command that makes the bundle again."""
    from safetensors.numpy import load_file

    from rllib_office.orchestration.training.pretrained import export_pretraining
    from rllib_office.pretrained.bundle import WEIGHTS_FILE
    from rllib_office.rl.initial_weights import checkpoint_weights

    pre_dir, pre = pretrained
    bundle = tmp_path / "bundle"
    meta = export_pretraining(pre_dir, bundle)
    weights, log_alpha = checkpoint_weights(pre["checkpoint"])
    kept = load_file(str(bundle / WEIGHTS_FILE))
    assert log_alpha and kept[f"log_alpha/{next(iter(log_alpha))}"][0] == pytest.approx(next(iter(log_alpha.values())))
    assert all(np.array_equal(kept[f"{mid}/{k}"], v) for mid, p in weights.items() for k, v in p.items())
    assert meta["pretraining"]["experiment"] == "pretrain_sac_smoke"

    over = {"online": {"real_days": 30, "learning_starts_days": 10, "eval_every_days": 10}}
    days = {}
    for name, init in (("checkpoint", pre_dir), ("bundle", bundle)):
        exp = load_experiment(EXPERIMENTS / "offline_online_sac_smoke.yaml", {"init_from": str(init), **over})
        summary = run_experiment(exp, tmp_path / f"from_{name}", progress=False)
        assert summary["simulated_days_pretraining"] == pre["simulated_days"]
        days[name] = pd.read_parquet(tmp_path / f"from_{name}" / "days.parquet")
    np.testing.assert_array_equal(np.stack(days["bundle"]["points"]), np.stack(days["checkpoint"]["points"]))
    np.testing.assert_array_equal(days["bundle"]["cost_usd"], days["checkpoint"]["cost_usd"])

    data = bytearray((bundle / WEIGHTS_FILE).read_bytes())
    data[-1] ^= 1
    (bundle / WEIGHTS_FILE).write_bytes(bytes(data))
    exp = load_experiment(EXPERIMENTS / "offline_online_sac_smoke.yaml", {"init_from": str(bundle)})
    refused = r"^experiment 'offline_online_sac_smoke': init_from: .*sha256.*export-weights"
    with pytest.raises(ConfigError, match=refused):
        resolve(exp)
