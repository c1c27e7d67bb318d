"""RLlib's offline algorithms on the suite's protocol (docs/offline_algorithms.md): each learns,
Cal-QL's clip bites, every one writes the suite's tables, a killed run resumes, the options of
another algorithm are refused before Ray, and a registered algorithm runs through the CLI."""

from __future__ import annotations

import json
import os
import shutil
import sys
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

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENTS = ROOT / "tune_configs" / "experiments"
ONLINE = ("cql", "cal_ql", "tqc", "iql")  # beside SAC, which test_train.py runs
# Small networks and a high lr, so a few hundred updates on 2 shared cores tell learning apart.
TINY = {
    "sac": {"hidden": [32, 32], "batch_size": 64, "actor_lr": 3e-3, "critic_lr": 3e-3, "initial_alpha": 0.1},
    "pretrain": {"updates_per_iteration": 50},
}
ITERATIONS = 2  # x 50 minibatches: SAC moves about 1.0, shuffled rewards below 0.1
CHEAP = {"cql": {"num_actions": 2}}  # CQL's regularizer samples fewer actions per state (10 shipped)


def _pretraining(algorithm: str, overrides: dict | None = None):
    """The shipped pretraining of `algorithm` (its options as shipped, but CHEAP), SAC's for `sac`."""
    cheap = CHEAP if algorithm in ("cql", "cal_ql") else {}
    return load_experiment(f"pretrain_{algorithm}_smoke", {**TINY, **cheap, **(overrides or {})})


# -- each algorithm learns ------------------------------------------------------------------
class _Bandit:
    """A one-state dataset of 2,048 uniformly random days whose reward is 2 sum(a): the best
    action is all ones. BC, which ignores rewards, gets days whose actions are N(0.6, 0.1)."""

    rows = 2048

    def __init__(self, shuffled: bool, cloned: bool) -> None:
        from rllib_office.sim.env import OfficeEnv

        self.obs, _ = OfficeEnv(scenario="officelearn-2021").reset(seed=0)
        rng = np.random.default_rng(0)
        if cloned:
            actions = np.clip(rng.normal(0.6, 0.1, (self.rows, 10)), -1, 1).astype(np.float32)
        else:
            actions = rng.uniform(-1, 1, (self.rows, 10)).astype(np.float32)
        rewards = (2.0 * actions.sum(1)).astype(np.float32)
        if shuffled:
            rng.shuffle(rewards)
        obs = np.repeat(self.obs[None].astype(np.float32), self.rows, 0)
        self.columns = {"obs": obs, "actions": actions, "rewards": rewards, "new_obs": obs}


def _learned_mean_action(algorithm: str, shuffled: bool = False) -> tuple[float, float]:
    """The policy's deterministic action (mean over the 10 hours) before and after training on the
    bandit (ITERATIONS x 50 minibatches), through the experiment's own AlgorithmConfig."""
    from ray.rllib.core.columns import Columns

    from rllib_office.orchestration.training.algo_config import algorithm_config
    from rllib_office.rl.offline_input import TransitionOfflineData
    from rllib_office.rl.replay import TransitionReplayBuffer

    bandit = _Bandit(shuffled, cloned=algorithm == "bc")

    class BanditData(TransitionOfflineData):
        def __init__(self, config):
            self.config, self.path = config, config.input_
            self.buffer = TransitionReplayBuffer(bandit.rows, seed=0)
            self.buffer.add({**bandit.columns, Columns.TERMINATEDS: np.ones(bandit.rows, bool)})
            self.locality_hints = self.learner_handles = self.module_spec = self.spaces = None

    cfg = algorithm_config(_pretraining(algorithm)).offline_data(input_=["bandit"], offline_data_class=BanditData)
    algo = cfg.training(eval_env_id=None).build_algo()  # (no evaluation on the office)
    try:
        before = float(algo.policy.deterministic_actions(bandit.obs)[0].mean())
        for _ in range(ITERATIONS):
            algo.train()
        return before, float(algo.policy.deterministic_actions(bandit.obs)[0].mean())
    finally:
        algo.stop()


# The algorithms seen learning the bandit in 100 minibatches. Not here: IQL (0.03 in 150
# minibatches, its expectile value net and advantage-weighted actor move slowly at this lr) and
# MARWIL (0.10 in 150): a bar they pass would be one the shuffled rewards pass too.
LEARNS = ("sac", "tqc", "cql", "cal_ql", "bc")


@pytest.mark.slow
@pytest.mark.parametrize("algorithm", LEARNS)
def test_each_algorithm_moves_its_policy_toward_the_best_action_of_a_tiny_dataset(algorithm):
    torch.manual_seed(0)
    before, after = _learned_mean_action(algorithm)
    assert after - before > 0.15, f"{algorithm}: the policy's mean action went {before:.3f} -> {after:.3f}"
    if algorithm == "bc":  # BC imitates the actions: the rewards are not its signal
        return
    torch.manual_seed(0)
    before_shuffled, after_shuffled = _learned_mean_action(algorithm, shuffled=True)
    # Rewards that no longer follow the actions: no pull toward the best action.
    moved = f"{before_shuffled:.3f} -> {after_shuffled:.3f}"
    assert after_shuffled - before_shuffled < (after - before) / 2, f"{algorithm}: shuffled rewards, still {moved}"


# -- Cal-QL's clip ---------------------------------------------------------------------------
def _critic_loss(learner, batch: dict) -> float:
    """Cal-QL's (CQL's) critic loss on `batch`, with the random draws of its forward pass fixed."""
    from ray.rllib.core import DEFAULT_MODULE_ID

    module = learner.module[DEFAULT_MODULE_ID]
    torch.manual_seed(1)
    fwd = module.forward_train(batch)
    learner.compute_loss_for_module(
        module_id=DEFAULT_MODULE_ID, config=learner.config.get_config_for_module(DEFAULT_MODULE_ID),
        batch=batch, fwd_out=fwd,
    )  # fmt: skip
    loss = float(learner._temp_losses[(DEFAULT_MODULE_ID, "qf_loss")].detach())
    learner._temp_losses.clear()
    return loss


def test_cal_ql_clips_the_policys_q_values_from_below_by_the_days_reward():
    """A batch whose reward (the reference) lies above every Q-value the regularizer sees changes
    Cal-QL's loss; one far below leaves it CQL's."""
    from ray.rllib.core.columns import Columns

    from rllib_office.orchestration.training.algo_config import algorithm_config
    from rllib_office.rl.offline_learners import CalQLTorchLearner
    from rllib_office.sim.env import OfficeEnv

    env = OfficeEnv(scenario="officelearn-2021")
    # The learner alone (no dataset, no env runner), so the target entropy is given, not RLlib's -|A|.
    overrides = {"sac": {**TINY["sac"], "target_entropy": -10.0}, "pretrain": {"dataset": "unused"}}
    learner = algorithm_config(load_experiment("pretrain_cal_ql_smoke", overrides)).build_learner()
    assert isinstance(learner, CalQLTorchLearner)
    rng = np.random.default_rng(0)
    obs = torch.as_tensor(np.stack([env.observation_space.sample() for _ in range(16)]), dtype=torch.float32)
    batch = {
        Columns.OBS: obs,
        Columns.NEXT_OBS: obs,
        Columns.ACTIONS: torch.as_tensor(rng.uniform(-1, 1, (16, 10)), dtype=torch.float32),
        Columns.TERMINATEDS: torch.ones(16, dtype=torch.bool),
        "n_step": torch.ones(16),
        "weights": torch.ones(16),
    }
    losses = {}
    for reference in (1e3, -1e3):  # far above and far below a fresh critic's Q-values
        for clip in (True, False):
            learner.clip = clip
            losses[reference, clip] = _critic_loss(learner, {**batch, Columns.REWARDS: torch.full((16,), reference)})
    learner.clip = True
    assert losses[1e3, True] != losses[1e3, False], "the reference above the policy's Q-values changed nothing"
    assert losses[-1e3, True] == losses[-1e3, False], "a reference below every Q-value changed the loss"


# -- the options of another algorithm, and init_from across networks -------------------------
@pytest.mark.parametrize(
    "config, overrides, message",
    [
        ("pretrain_iql_smoke", {"cql": {"min_q_weight": 1.0}}, "`cql.min_q_weight`: algorithm 'iql' takes no `cql`"),
        ("pretrain_cql_smoke", {"iql": {"beta": 1.0}}, "`iql.beta`: algorithm 'cql' takes no `iql`"),
        ("offline_online_sac_smoke", {"tqc": {"n_critics": 2}}, "algorithm 'sac' takes no `tqc`"),
        ("pretrain_cql_smoke", {"cql": {"min_q_weightt": 1.0}}, "cql.min_q_weightt: unknown field"),
        ("pretrain_sac_smoke", {"algorithm": "dqn"}, "unknown algorithm 'dqn'; available: sac, cql"),
        ("online_sac_smoke", {"algorithm": "bc", "bc": {"bc_logstd_coeff": 0.0}}, "learns from a dataset only"),
        ("dagger_sac_smoke", {"algorithm": "cql"}, "kind 'dagger_sac' runs SAC only"),
        ("pretrain_sac_smoke", {"algorithm_options": {"x": 1}}, "algorithm 'sac' takes no algorithm_options"),
    ],
)
def test_an_option_the_algorithm_does_not_take_is_refused_in_one_line(config, overrides, message):
    with pytest.raises(ConfigError, match="^[^\n]*$") as err:
        load_experiment(config, overrides)
    assert message in str(err.value)


def test_init_from_a_run_of_other_networks_is_refused_before_ray(tmp_path):
    run, ckpt = tmp_path / "pretrain_iql", tmp_path / "pretrain_iql" / "checkpoint"
    ckpt.mkdir(parents=True)
    (run / "summary.json").write_text(json.dumps({"checkpoint": str(ckpt)}))
    (run / "experiment.json").write_text(json.dumps({"algorithm": "iql"}))
    with pytest.raises(ConfigError, match="trained algorithm 'iql', whose weights do not load into 'cql'"):
        resolve(load_experiment("offline_online_cql_smoke", {"init_from": str(run)}))
    resolve(load_experiment("offline_online_iql_smoke", {"init_from": str(run)}))  # the same networks: fine


# -- the same tables, and a resume without a lost or doubled day ------------------------------
SHORT = {"online": {"real_days": 40, "learning_starts_days": 20, "eval_every_days": 20}}


@pytest.mark.slow
@pytest.mark.parametrize("algorithm", ONLINE)
def test_every_algorithm_writes_the_suites_day_and_evaluation_tables(ray_session, algorithm, tmp_path):
    options = {k: v for k, v in _pretraining(algorithm).model_dump().items() if k in ("cql", "iql", "tqc")}
    exp = load_experiment("online_sac_smoke", {"sac": TINY["sac"], **SHORT, "algorithm": algorithm, **options})
    summary = run_experiment(exp, tmp_path / "run", progress=False)
    days = pd.read_parquet(tmp_path / "run" / "days.parquet")
    evals = pd.read_parquet(tmp_path / "run" / "evals.parquet")
    assert list(days.columns) == list(DAY_COLUMNS) and days["day"].tolist() == list(range(40))
    # An evaluation row is a day row at the real-day count it was taken at: after the first
    # iteration (day 0's policy has a row, control/evaluation.py), then every eval_every_days.
    first = exp.online.days_per_iteration
    assert list(evals.columns) == list(DAY_COLUMNS) and evals["day"].tolist() == [first, 20, 40]
    assert summary["real_days"] == 40


def _cql_online_cmd(run: Path, days: int) -> list[str]:
    sets = ["algorithm=cql", f"online.real_days={days}", "online.checkpoint_every_iterations=2",
            f"online.checkpoints_to_keep={own_session.KEEP_ALL}", "sac.hidden=[32,32]",
            "online.learning_starts_days=20"]  # fmt: skip
    cql = _pretraining("cql").cql.model_dump()
    sets += [f"cql.{k}={str(v).lower() if isinstance(v, bool) else v}" for k, v in cql.items()]
    cmd = [sys.executable, "-m", "rllib_office.cli", "train", str(EXPERIMENTS / "online_sac_smoke.yaml")]
    return cmd + ["--out", str(run), "--num-cpus", "2"] + [a for s in sets for a in ("--set", s)]


@pytest.mark.slow
def test_a_killed_cql_run_resumes_without_a_lost_or_doubled_day(tmp_path):
    env = {**os.environ, "RAY_ADDRESS": "", "TUNE_GLOBAL_CHECKPOINT_S": "1"}
    cmd = _cql_online_cmd(tmp_path / "run", 120)
    own_session.kill_once_restorable(cmd, env, tmp_path / "run", checkpoint_every=2, timeout=600)
    assert not (tmp_path / "run" / "summary.json").exists()
    second = own_session.run(cmd, env, timeout=900)
    assert second.returncode == 0, second.stderr[-2000:]
    whole = own_session.run(_cql_online_cmd(tmp_path / "whole", 120), env, timeout=900)
    assert whole.returncode == 0, whole.stderr[-2000:]
    own_session.assert_the_uninterrupted_days(tmp_path / "run", tmp_path / "whole")


# -- bring your own algorithm ----------------------------------------------------------------
@pytest.mark.slow
def test_a_registered_algorithm_runs_through_the_cli(tmp_path):
    """docs/examples/own_algorithm/sac_bc.py as shipped, found through an entry point of the group
    rllib_office.algorithms (a dist-info on PYTHONPATH, as an installed package has), in the
    driver and in the Tune trial's worker."""
    site = tmp_path / "site"
    shutil.copytree(ROOT / "docs" / "examples" / "own_algorithm", site)
    info = site / "sac_bc_example-0.1.dist-info"
    info.mkdir()
    (info / "METADATA").write_text("Metadata-Version: 2.1\nName: sac-bc-example\nVersion: 0.1\n")
    (info / "entry_points.txt").write_text("[rllib_office.algorithms]\nsac_bc = sac_bc\n")
    env = {**os.environ, "RAY_ADDRESS": "", "PYTHONPATH": os.pathsep.join([str(ROOT), str(site)])}
    run = tmp_path / "run"
    cmd = [sys.executable, "-m", "rllib_office.cli", "train", str(EXPERIMENTS / "online_sac_smoke.yaml"),
           "--out", str(run), "--num-cpus", "2", "--set", "algorithm=sac_bc", "--set", "sac.hidden=[32,32]",
           "--set", "online.real_days=40", "--set", "online.learning_starts_days=20",
           "--set", "online.eval_every_days=20", "--set", "algorithm_options.bc_weight=0.5"]  # fmt: skip
    out = own_session.run(cmd, env, timeout=900)
    assert out.returncode == 0, out.stderr[-2000:]
    assert json.loads((run / "experiment.json").read_text())["algorithm"] == "sac_bc"
    assert pd.read_parquet(run / "days.parquet")["day"].tolist() == list(range(40))
    results = [json.loads(line) for f in run.glob("tune/*/*/result.json") for line in f.read_text().splitlines()]
    assert any("bc_loss" in r["learners"]["default_policy"] for r in results if "learners" in r)
    bad = own_session.run([*cmd[:-1], "algorithm_options.bc_weight=-1"], env, timeout=120)
    assert bad.returncode == 2 and "bc_weight" in bad.stderr
