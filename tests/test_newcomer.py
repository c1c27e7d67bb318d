"""A newcomer's first hour: every mistake is one line and exit 2 before Ray starts, with nothing
written into --out; the commands agree on where a named dataset lives; the help reads as help."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from rllib_office.cli import app
from rllib_office.data.locate import DATA_ENV, dataset_location
from rllib_office.errors import ConfigError

ROOT = Path(__file__).resolve().parents[1]
EXPERIMENTS = ROOT / "tune_configs" / "experiments"
ONLINE = str(EXPERIMENTS / "online_sac_smoke.yaml")
PRETRAIN = str(EXPERIMENTS / "pretrain_sac_smoke.yaml")


@pytest.fixture()
def damaged_dataset(tmp_path: Path) -> Path:
    """A dataset folder whose metadata.json is whole but one of the files it lists is gone."""
    from rllib_office.data.metadata import REQUIRED_KEYS
    from rllib_office.data.schema import SCHEMA_VERSION

    folder = tmp_path / "damaged"
    folder.mkdir()
    meta = {key: None for key in REQUIRED_KEYS} | {"schema_version": SCHEMA_VERSION}
    meta["files"] = [{"name": "part-00000-000.parquet", "rows": 10, "bytes": 100}]
    (folder / "metadata.json").write_text(json.dumps(meta))
    return folder


def _damaged_metadata(tmp_path: Path) -> Path:
    folder = tmp_path / "torn"
    folder.mkdir()
    (folder / "metadata.json").write_text('{"dataset_id": "smoke", "files": [')
    return folder


# (what the newcomer got wrong, the command after `rllib-office`, a fragment of the one line)
MISTAKES = [
    ("wrong scenario", ["train", ONLINE, "--set", "scenario=officelearn-2012"], "unknown scenario 'officelearn-2012'"),
    ("wrong file", ["train", "tune_configs/experiments/online_sac_smok.yaml"], "does not exist"),
    ("unknown field", ["train", ONLINE, "--set", "online.real_dayz=100"], "did you mean 'real_days'?"),
    ("negative seed", ["train", ONLINE, "--set", "seed=-1"], "seed: Input should be greater than or equal to 0"),
    ("negative --num-cpus", ["train", ONLINE, "--num-cpus", "-2"], "--num-cpus: a number of CPUs >= 1"),
    ("gamma above 1", ["train", ONLINE, "--set", "sac.gamma=1.5"], "sac.gamma: Input should be less than or equal"),
    ("infinite lr", ["train", ONLINE, "--set", "sac.actor_lr=.inf"], "sac.actor_lr: Input should be a finite number"),
    ("adam beta of 1", ["train", ONLINE, "--set", "sac.adam_betas=[0.9,1.0]"], "sac.adam_betas.1"),
    ("offline replay, no pretraining", ["train", ONLINE, "--set", "online.offline_fraction=0.5"], "no pretraining"),
    ("offline replay of 1", ["train", ONLINE, "--set", "online.offline_fraction=1"], "offline_fraction: Input should"),
    ("planning on rtp", ["train", "dagger_sac_smoke", "--set", "scenario=officelearn-2021-rtp"], "one fixed"),
    ("missing dataset", ["train", PRETRAIN, "--set", "pretrain.dataset=./no/such/data"], "holds no dataset"),
    ("missing named dataset", ["train", PRETRAIN], "make it with `rllib-office dataset generate smoke`"),
    ("damaged dataset", ["train", PRETRAIN, "--set", "pretrain.dataset={damaged}"], "the dataset is damaged"),
    ("torn metadata", ["train", PRETRAIN, "--set", "pretrain.dataset={torn}"], "not valid JSON"),
    ("wrong sweep field", ["sweep", "paper_figure_smoke", "--set", "grid.sead=[0]"], "sead: unknown field"),
    ("unknown sweep key", ["sweep", "paper_figure_smoke", "--set", "max_concurent_trials=2"], "did you mean"),
    ("negative seed in a grid", ["sweep", "two_stage_smoke", "--set", "grid.seed=[0,-1]"], "seed=-1"),
    ("sweep --num-cpus 0", ["sweep", "two_stage_smoke", "--num-cpus", "0"], "--num-cpus"),
    ("empty loguniform", ["sweep", "two_stage_smoke", "--set", "sample={sac.actor_lr: {loguniform: [0, 1]}}"], "> 0"),
    ("unknown dataset config", ["dataset", "generate", "smok"], "unknown name 'smok'"),
    ("misspelled experiment", ["train", "online_sac_smok"], "did you mean 'online_sac_smoke'"),
    ("misspelled sweep", ["sweep", "paper_figur"], "did you mean 'paper_figure'"),
    (
        "a fine-tuning without its pretraining",
        ["train", "offline_reverse_dagger_sac_screened", "--set", "init_from={missing_run}"],
        "make it with `rllib-office train pretrain_sac --out {missing_run}`",
    ),
]


@pytest.mark.parametrize(("what", "args", "says"), MISTAKES, ids=[m[0] for m in MISTAKES])
def test_a_newcomers_mistake_is_one_line_exit_2_and_nothing_written(
    what, args, says, tmp_path, damaged_dataset, monkeypatch
):
    import rllib_office.ray_setup

    started = []  # every command reaches Ray through init_ray (imported where it is called)
    monkeypatch.setattr(rllib_office.ray_setup, "init_ray", lambda *a, **k: started.append(a) or pytest.fail("Ray"))
    monkeypatch.setenv(DATA_ENV, str(tmp_path / "no_datasets_here"))  # named datasets: none made yet
    monkeypatch.chdir(ROOT)
    out = tmp_path / "out"
    torn = _damaged_metadata(tmp_path)
    missing_run = str(tmp_path / "pretrain_sac")  # named for the shipped experiment that makes it
    args = [
        a.replace("{damaged}", str(damaged_dataset)).replace("{torn}", str(torn)).replace("{missing_run}", missing_run)
        for a in args
    ]
    says = says.replace("{missing_run}", missing_run)
    result = CliRunner().invoke(app, [*args, "--out", str(out)])
    assert result.exit_code == 2, (what, result.output, result.exception)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("rllib-office: error: "), result.stderr
    assert says in lines[0], lines[0]
    assert not out.exists(), f"{what}: wrote into --out"
    assert not started, f"{what}: Ray started"  # (another test's Ray may be up in this process)


def test_an_unknown_dataset_name_without_out_lists_the_names(monkeypatch):
    """`dataset generate NAME` without --out: a typo gets the close names, anything else all of them
    (not "--out: needed"), before Ray starts."""
    monkeypatch.chdir(ROOT)
    typo = CliRunner().invoke(app, ["dataset", "generate", "smok"])
    assert typo.exit_code == 2 and "did you mean 'smoke'?" in typo.stderr, typo.stderr
    unknown = CliRunner().invoke(app, ["dataset", "generate", "nothing-like-it"])
    assert unknown.exit_code == 2 and "available: paper, rtp, rtp_smoke, smoke" in unknown.stderr, unknown.stderr
    assert "--out: needed" not in unknown.stderr


def test_named_datasets_live_in_one_place(tmp_path, monkeypatch):
    """The paper's pretraining names its dataset; the data root decides its folder for every command."""
    from rllib_office.orchestration.config.experiment import load_experiment

    monkeypatch.setenv(DATA_ENV, str(tmp_path))
    name = load_experiment("pretrain_sac").pretrain.dataset  # a missing named dataset is fine: a sweep makes it
    assert dataset_location(name) == tmp_path / "paper"
    assert dataset_location("./paper") == (Path.cwd() / "paper").resolve()  # a path stays a path


def _help(*args: str) -> str:
    """The help text of `rllib-office ARGS --help`, as words (rich's boxes and wrapping removed)."""
    out = CliRunner().invoke(app, [*args, "--help"]).output
    return " ".join(out.replace("│", " ").split())


def test_help_shows_flags_as_flags_and_speaks_to_a_user():
    top = _help()
    assert "Start with `rllib-office quickstart`" in top and "one short function" not in top
    sweep = _help("sweep")
    assert "--resume Continue" in sweep and "<bool>" not in sweep
    assert "--num-cpus <int>" in sweep  # an option that takes a value still shows its type
    quick = _help("quickstart")
    assert "--pretrain" in quick and "OUT/sweep/report" in quick and "results.md" in quick
    assert all(png in quick for png in ("cost_vs_real_days.png", "policy_vs_real_days.png"))


def test_ls_lists_a_tune_experiment_by_a_relative_path(ray_session, tmp_path, monkeypatch):
    """`rllib-office ls DIR` reads a Tune experiment folder given relative to the working folder
    (`tune ls` hands a relative path to pyarrow, which refuses it)."""
    from ray import tune

    def trainable(config):
        tune.report({"score": config["x"]})

    tuner = tune.Tuner(
        trainable,
        param_space={"x": tune.grid_search([1, 2])},
        run_config=tune.RunConfig(name="exp", storage_path=str(tmp_path / "sweeps"), verbose=0),
    )
    tuner.fit()
    monkeypatch.chdir(tmp_path)
    result = CliRunner().invoke(app, ["ls", "sweeps/exp"])
    assert result.exit_code == 0, (result.output, result.exception)
    assert "config/x" in result.output and result.output.count("_0000") == 2, result.output
    missing = CliRunner().invoke(app, ["ls", "sweeps"])  # no experiment there: one line
    assert missing.exit_code == 2 and "holds no Tune experiment" in missing.stderr


def test_ls_names_trials_by_label_and_seed_with_their_scores(monkeypatch):
    """`rllib-office ls` of a sweep's tables (here kept ones, by a relative path): label, seed,
    data cost and $/yr of every trial, read from its trial.json and summary.json."""
    monkeypatch.chdir(ROOT)
    result = CliRunner().invoke(app, ["ls", "docs/results/balanced_replay"])
    assert result.exit_code == 0, (result.output, result.exception)
    rows = [line.split() for line in result.output.splitlines() if line.startswith("Offline-Online SAC")]
    assert len(rows) == 10, result.output
    assert ["0.35", "1", "2,000", "1,523", "23,036"] == [rows[3][2].split("=")[1], *rows[3][3:]], rows[3]


def test_a_sweep_makes_a_missing_named_dataset(ray_session, tmp_path, monkeypatch, capsys):
    from rllib_office.orchestration.config.sweep import load_sweep
    from rllib_office.orchestration.training.sweep import make_missing_datasets

    monkeypatch.setenv(DATA_ENV, str(tmp_path))
    resolved = load_sweep("pretrain_ablation_smoke")
    made = make_missing_datasets(resolved, progress=False)
    assert made == [tmp_path / "smoke"] and (tmp_path / "smoke" / "metadata.json").exists()
    assert "dataset 'smoke' is missing: making it in" in capsys.readouterr().out
    assert make_missing_datasets(resolved, progress=False) == []  # there now: kept
    shutil.rmtree(tmp_path / "smoke")


def test_the_report_explains_the_gap_between_deployed_and_policy_costs():
    import pandas as pd

    from rllib_office.orchestration.report.tables import Trial, group_figures
    from rllib_office.orchestration.report.text import group_lines, shows_markdown
    from rllib_office.sim.baselines import all_baselines
    from rllib_office.sim.scenario import load_scenario

    scenario = load_scenario("officelearn-2021")
    base = all_baselines(scenario)
    tou, oracle = base["tou"].usd_per_day, base["oracle"].usd_per_day

    def trial(group: str, deployed: float, policy: float) -> Trial:
        days = pd.DataFrame(
            {"day": range(200), "cost_usd": [deployed] * 200, "co2_kg": [2.0] * 200, "energy_kwh": [400.0] * 200}
        )
        evals = pd.DataFrame({"day": [0, 100, 200], "cost_usd": [policy] * 3})
        summary = {"window_days": 50, "tou_usd_per_day": tou, "oracle_usd_per_day": oracle}
        summary |= {"oracle_usd_per_year": base["oracle"].usd_per_year, "simulated_days": 0, "wall_time_s": 1.0}
        return Trial(group=group, kind="online_sac", summary=summary, days=days, evals=evals)

    explores = [trial("Explorer", tou + 20, tou - 5)]
    lines = group_lines(explores, scenario, base)
    md = shows_markdown(lines, group_figures(explores, scenario), base, 50, "Explorer above TOU.")
    assert "## What a good run shows\n\nExplorer above TOU." in md
    assert "data cost: never" in md and "exploration, paid for" in md
    steady = [trial("Steady", tou - 5, tou - 5)]
    md = shows_markdown(group_lines(steady, scenario, base), group_figures(steady, scenario), base, 50, "")
    assert "data cost: 0 real days" in md and "below TOU" in md and "exploration, paid for" not in md
    assert "What a good run shows" not in md


def test_a_progress_bar_in_a_log_file_writes_a_few_plain_lines(capsys):
    from rllib_office.progress import progress_bar

    with progress_bar(1000, "pretraining x", "row", mininterval=0) as bar:  # not a tty under capsys
        for _ in range(10):
            bar.update(100)
    err = capsys.readouterr().err
    assert "\r" not in err and err.splitlines()[-1].startswith("pretraining x: 100%")
    with progress_bar(1000, "pretraining x", "row") as bar:  # the default: a line per 30 s at most
        for i in range(1000):
            bar.set_postfix(eval_usd_per_day=i, refresh=False)
            bar.update(1)
    assert len(capsys.readouterr().err.splitlines()) <= 3


def test_a_resumed_quickstart_says_what_it_kept_and_what_it_runs(tmp_path):
    from rllib_office.orchestration.quickstart import resumed_text

    for name in ("SweepTrial_a", "SweepTrial_b"):
        (tmp_path / name).mkdir()
        (tmp_path / name / "trial.json").write_text("{}")
    text = resumed_text(tmp_path, 6)
    assert "kept 2 of 6 finished trials" in text and "the 4 other trials" in text
    assert "runs nothing more" in resumed_text(tmp_path, 2)


def test_the_shipped_pretraining_is_the_papers_and_checks_its_weights(tmp_path):
    """The main job's Offline-Online SAC fine-tunes the package's bundle of pretrain_sac (the
    paper's 768,000 days, 15 epochs); its sha256 is checked and what made it is said."""
    from rllib_office.orchestration.config.sweep import load_sweep
    from rllib_office.orchestration.quickstart import pretraining_text
    from rllib_office.orchestration.training.resolve import resolve
    from rllib_office.pretrained import shipped_pretraining
    from rllib_office.pretrained.bundle import WEIGHTS_FILE, verify_bundle

    folder = shipped_pretraining("pretrain_sac")
    assert folder is not None, "rllib_office/pretrained/pretrain_sac is missing: rllib-office quickstart --pretrain"
    meta = verify_bundle(folder)
    assert meta["pretraining"]["experiment"] == "pretrain_sac" and meta["pretraining"]["dataset"] == "paper"
    assert (folder / WEIGHTS_FILE).stat().st_size < 5_000_000  # small enough to ship
    assert "checked" in pretraining_text() and "quickstart --pretrain" in pretraining_text()
    resolved = load_sweep("quickstart")
    fine_tuned = [e for e in resolved.every_experiment() if e.init_from is not None]
    assert fine_tuned and all(e.init_from == str(folder) for e in fine_tuned)
    assert all(e.online.offline_fraction == 0 for e in fine_tuned)  # the paper's protocol: no balanced replay
    assert resolve(fine_tuned[0]).init_checkpoint == str(folder)
    copy = tmp_path / "pretrain_sac"
    shutil.copytree(folder, copy)
    data = bytearray((copy / WEIGHTS_FILE).read_bytes())
    data[len(data) // 2] ^= 1
    (copy / WEIGHTS_FILE).write_bytes(bytes(data))
    with pytest.raises(ConfigError, match="sha256"):
        verify_bundle(copy)


def test_the_configuration_reference_is_current():
    """docs/configuration.md is generated from the models; a field added without regenerating it fails."""
    import subprocess
    import sys

    out = subprocess.run(
        [sys.executable, str(ROOT / "scripts" / "config_reference.py"), "--check"], capture_output=True, text=True
    )
    assert out.returncode == 0, out.stderr


@pytest.mark.slow  # an online smoke run: 27 s on 2 cores
def test_an_online_run_keeps_only_its_last_checkpoints(ray_session, tmp_path):
    """checkpoints_to_keep: 2 of the 5 checkpoints of a 100-day run stay on disk, the last among them."""
    from rllib_office.orchestration.config.experiment import load_experiment
    from rllib_office.orchestration.training.train import run_experiment

    online = {"real_days": 100, "checkpoint_every_iterations": 2, "checkpoints_to_keep": 2}
    exp = load_experiment(ONLINE, {"online": online})
    summary = run_experiment(exp, tmp_path / "run", progress=False)
    kept = sorted((tmp_path / "run" / "tune").glob("*/*/checkpoint_*"))
    assert len(kept) == 2, kept
    assert Path(summary["checkpoint"]) == kept[-1]


def test_a_sweep_resumes_across_changed_words_but_not_changed_trials():
    from rllib_office.orchestration.config.sweep import load_sweep
    from rllib_office.orchestration.training.sweep import _what_runs

    base = load_sweep("quickstart").model_dump(mode="json")
    reworded = load_sweep("quickstart", {"expect": "other words", "description": "x"}).model_dump(mode="json")
    regridded = load_sweep("quickstart", {"grid": {"seed": [0, 1]}}).model_dump(mode="json")
    assert _what_runs(base) == _what_runs(reworded) and _what_runs(base) != _what_runs(regridded)


def test_a_run_resumes_across_changed_scoring_but_not_changed_days():
    """A run interrupted before a scoring option existed (e.g. `score.dip_days`) resumes under it;
    a changed seed is another run."""
    from rllib_office.orchestration.config.experiment import load_experiment
    from rllib_office.orchestration.training.train import _what_runs

    base = load_experiment(ONLINE).model_dump(mode="json")
    rescored = load_experiment(ONLINE, {"score": {"dip_days": 7, "window_days": 5}}).model_dump(mode="json")
    reseeded = load_experiment(ONLINE, {"seed": 9}).model_dump(mode="json")
    assert base != rescored and _what_runs(base) == _what_runs(rescored) and _what_runs(base) != _what_runs(reseeded)
