"""Sweep parts: group labels, the ablation's checkpoint picking, sampled dimensions and num_samples."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from rllib_office.orchestration.config.sweep import Domain, load_sweep
from rllib_office.orchestration.training.sweep import evenly_spaced, group_label


def test_group_labels_keep_the_values_as_they_are():
    assert group_label("Online SAC", {"sac.activation": "tanh"}) == "Online SAC, sac.activation=tanh"
    assert group_label("X", {"online.days_per_iteration": 25, "sac.tau": 0.01}) == (
        "X, online.days_per_iteration=25, sac.tau=0.01"
    )
    # The pretraining checkpoint reads as words, sorted among the fields as it always was.
    assert group_label("Offline-Online SAC", {"sac.activation": "elu", "online.real_days": 400}, 1234567) == (
        "Offline-Online SAC, online.real_days=400, pretrained on 1,234,567 days, sac.activation=elu"
    )
    assert group_label("Y", {}) == "Y"


@pytest.mark.parametrize(
    "n, want",
    [
        (1, [7]),  # the final checkpoint alone
        (2, [3, 7]),
        (4, [1, 3, 5, 7]),  # 4 of 8: the 2nd, 4th, 6th and 8th
        (3, [2, 4, 7]),  # round(8/3) = 3rd, round(16/3) = 5th, 8th
        (8, [0, 1, 2, 3, 4, 5, 6, 7]),
    ],
)
def test_the_ablation_picks_evenly_spaced_checkpoints_ending_with_the_last(n, want):
    checkpoints = [Path(f"checkpoint_{i:06d}") for i in range(8)]
    assert evenly_spaced(checkpoints, n) == [checkpoints[i] for i in want]


def test_sampled_domains_draw_inside_their_bounds_with_their_law():
    rng_draws = 4000
    lo, hi = 1e-5, 1e-1
    log = np.array(Domain(loguniform=(lo, hi)).tune_domain().sample(size=rng_draws))
    assert log.min() >= lo and log.max() <= hi
    # Log-uniform: a quarter of the draws in each decade; a uniform law would put 90% in the top one.
    per_decade = np.histogram(np.log10(log), bins=[-5, -4, -3, -2, -1])[0] / rng_draws
    np.testing.assert_allclose(per_decade, 0.25, atol=0.04)
    uni = np.array(Domain(uniform=(2.0, 3.0)).tune_domain().sample(size=rng_draws))
    assert uni.min() >= 2.0 and uni.max() <= 3.0 and abs(uni.mean() - 2.5) < 0.03
    ints = np.array(Domain(randint=(3, 6)).tune_domain().sample(size=rng_draws))
    assert set(ints.tolist()) == {3, 4, 5}  # the high bound excluded, as Tune's randint
    assert set(Domain(choice=["tanh", "relu"]).tune_domain().sample(size=200)) == {"tanh", "relu"}


def _sample_sweep(tmp_path: Path, num_samples: int) -> Path:
    data = {
        "name": "sampled",
        "experiments": ["online_sac_smoke"],
        "overrides": {"online": {"real_days": 20, "learning_starts_days": 10, "eval_every_days": 10}},
        "grid": {"seed": [0]},
        "sample": {"sac.tau": {"uniform": [0.001, 0.02]}},
        "num_samples": num_samples,
        "max_concurrent_trials": 1,
    }
    path = tmp_path / "sweep.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_num_samples_counts_trials_before_ray(tmp_path):
    s = load_sweep(_sample_sweep(tmp_path, 3))
    assert s.trials == 3 and s.real_days == 3 * 20


@pytest.mark.slow
def test_a_sampled_sweep_runs_num_samples_trials_each_with_its_own_draw(ray_session, tmp_path):
    from rllib_office.orchestration.training.sweep import run_sweep

    out = tmp_path / "exp"
    trials = run_sweep(load_sweep(_sample_sweep(tmp_path, 3)), out, progress=False)
    assert len(trials) == 3 and {t["status"] for t in trials} == {"finished"}
    taus = [t["params"]["sac.tau"] for t in trials]
    assert len(set(taus)) == 3 and all(0.001 <= v <= 0.02 for v in taus)
    for t in trials:  # the trial ran the drawn value, and its group says which
        exp = json.loads((out / t["trial"] / "experiment.json").read_text())
        assert exp["sac"]["tau"] == t["params"]["sac.tau"] and f"sac.tau={exp['sac']['tau']}" in t["group"]


@pytest.mark.slow
def test_a_trial_that_died_in_setup_is_reported_and_the_others_written(tmp_path):
    """Tune keeps no config for a trial whose actor died in setup; write_trials must still write
    every finished trial's tables and trials.json, and say which trial to retry with --resume
    (it raised AttributeError on `result.config.items()` and wrote nothing)."""
    from types import SimpleNamespace

    from rllib_office.orchestration.training.sweep import SweepIncomplete, write_trials
    from rllib_office.storage import location

    dead = SimpleNamespace(path=str(tmp_path / "SweepTrial_dead"), config=None, error=RuntimeError("setup failed"))
    with pytest.raises(SweepIncomplete, match="SweepTrial_dead: setup failed"):
        write_trials(None, [dead], location(tmp_path))
    assert json.loads((tmp_path / "trials.json").read_text()) == [{"trial": "SweepTrial_dead", "status": "error"}]


def test_a_sweeps_progress_bar_names_a_trial_by_its_label_varied_fields_and_seed():
    from rllib_office.orchestration.config.sweep import load_sweep
    from rllib_office.orchestration.training.train import trial_label

    labels = load_sweep("balanced_replay").labels
    config = {"experiment": "offline_online_sac", "online.offline_fraction": 0.35, "seed": 2}
    assert trial_label(config, labels) == "Offline-Online SAC, online.offline_fraction=0.35, seed 2"
    assert "SweepTrial" not in trial_label({"experiment": "offline_online_sac", "seed": 0}, labels)

    from rllib_office.orchestration.training.train import progress_callback

    class Trial:  # what the callback reads of Tune's Trial: its id, config, status, last result
        def __init__(self, trial_id: str, config: dict) -> None:
            self.trial_id, self.config, self.status, self.last_result = trial_id, config, "RUNNING", {}

        def __str__(self) -> str:
            return f"SweepTrial_6af69_{self.trial_id}"

    bar = progress_callback(100, "day", "real_days", "sweep", dict(labels))
    trials = [Trial("00000", {"experiment": "offline_online_sac", "seed": 0}), Trial("00001", config)]
    for t in trials:
        bar.on_trial_result(1, trials, t, {"real_days": 10, "eval_cost_usd_per_day": 50.0})
    assert "trial=Offline-Online SAC, online.offline_fraction=0.35, seed 2" in bar.bar.postfix, bar.bar.postfix
    bar.on_experiment_end(trials)


@pytest.mark.parametrize(
    ("name", "pairs", "trials"),
    [
        (
            "offline_to_online",
            {"sac": "pretrain_sac", "cql": "pretrain_cql", "cal_ql": "pretrain_cal_ql", "tqc": "pretrain_tqc",
             "iql": "pretrain_iql"},
            25,
        ),
        ("offline_to_online_rtp", {"sac": "pretrain_sac_rtp", "cql": "pretrain_cql_rtp"}, 10),
    ],
)  # fmt: skip
def test_offline_to_online_counts_each_fine_tuning_from_its_own_pretraining_before_ray(name, pairs, trials):
    """Each fine-tuning starts from the pretraining of its own algorithm (or the shipped SAC
    bundle), 5 seeds x 2,000 real days, counted before Ray starts."""
    s = load_sweep(name)
    assert s.trials == trials and s.real_days == trials * 2000
    assert all(s.needs_init.values()) and s.sweep.pretrain is None
    started = {e["algorithm"] if "algorithm" in e else "sac": Path(e["init_from"]).name for e in s.experiments.values()}
    assert started == pairs
    assert {e.get("scenario") for e in s.experiments.values()} == (
        {"officelearn-2021-rtp"} if name.endswith("rtp") else {"officelearn-2021"}
    )


def test_an_experiments_relative_init_from_names_the_folder_where_the_sweep_was_started(tmp_path, monkeypatch):
    """Tune runs each trial in a working folder of its own, where it validates its experiment
    again: the experiment's relative `init_from` must already name the folder under the
    command's working directory, not one under the trial's."""
    s = load_sweep("offline_to_online")
    started = Path.cwd()
    monkeypatch.chdir(tmp_path)
    exp = s.trial_experiment({"experiment": "offline_online_cql", "seed": 0}, None)
    assert exp.init_from == str(started / "results" / "pretrain_cql")
