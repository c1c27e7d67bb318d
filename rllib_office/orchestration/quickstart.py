"""The README's main job: the paper's protocol in miniature on Ray's embedded cluster.

baselines of both scenarios -> the paper's pretraining, as the package ships it (a bundle:
rllib_office/pretrained/pretrain_sac, checked by its sha256; `--pretrain` makes it again from the
`paper` dataset with the suite's own commands) -> the `quickstart` sweep (Online SAC,
Offline-Online SAC fine-tuned from that pretraining, and Optuna's GP, 3 seeds each) -> the report
(PNGs, results.md with the paper's claims set beside this run's seeds). Every step is the same
library call the full reproduction makes (`rllib-office sweep paper_figure`). A rerun resumes:
finished trials are kept, and it says so. It sits above both training/ (the sweep) and report/
(what the sweep showed), which never import each other upward.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import typer

SWEEP = "quickstart"  # tune_configs/sweeps/quickstart.yaml
PRETRAINING = "pretrain_sac"  # the experiment whose shipped bundle the sweep's Offline-Online SAC fine-tunes


def _step(text: str) -> None:
    typer.secho(f"\n== {text}", bold=True)


def run_quickstart(out: Path, num_cpus: int | None = None, pretrain: bool = False) -> Path:
    """Runs every step into `out`; returns the report folder. `pretrain`: make the shipped
    pretraining again first (the `paper` dataset, `pretrain_sac`, its bundle)."""
    from rllib_office.orchestration.config.sweep import load_sweep
    from rllib_office.orchestration.report.build import build_report
    from rllib_office.orchestration.report.terminal import baselines_table, results_table
    from rllib_office.orchestration.training.sweep import SWEEP_FILE, run_sweep
    from rllib_office.ray_setup import init_ray
    from rllib_office.sim.baselines import all_baselines
    from rllib_office.sim.scenario import load_scenario

    start = time.time()
    out = out.resolve()
    _step("1/4 baselines (TOU, Flat, Oracle by exhaustive search)")
    for name in ("officelearn-2021", "paper"):
        s = load_scenario(name)
        typer.echo(baselines_table(s, all_baselines(s)))

    resolved = load_sweep(SWEEP)  # validated before Ray starts
    init_ray(num_cpus=num_cpus)
    _step(f"2/4 the paper's pretraining ({PRETRAINING})")
    if pretrain:
        _make_pretraining(out / PRETRAINING)
    typer.echo(pretraining_text())

    sweep_dir = out / "sweep"
    resume = (sweep_dir / SWEEP_FILE).exists()
    _step(
        f"3/4 sweep {SWEEP!r}: {resolved.trials} trials "
        f"({', '.join(resolved.labels.values())}; {resolved.real_days:,} real days in all) -> {sweep_dir}"
    )
    if resume:
        typer.echo(resumed_text(sweep_dir, resolved.trials))
    run_sweep(resolved, sweep_dir, resume=resume)

    _step(f"4/4 report -> {sweep_dir / 'report'}")
    report = build_report(sweep_dir)
    typer.echo(results_table(json.loads((report / "results.json").read_text())))
    typer.echo(f"every column, the savings and the paper's figures: {report / 'results.md'}")
    typer.echo(f"plots: {', '.join(str(p) for p in sorted(report.glob('*.png')))}")
    typer.echo(f"quickstart done in {time.time() - start:.0f} s")
    return report


def pretraining_text() -> str:
    """What the shipped pretraining is, checked (a damaged bundle fails here in one line)."""
    from rllib_office.errors import ConfigError
    from rllib_office.pretrained import SHIPPED_DIR, shipped_pretraining
    from rllib_office.pretrained.bundle import verify_bundle

    folder = shipped_pretraining(PRETRAINING)
    if folder is None:
        raise ConfigError(
            f"{SHIPPED_DIR / PRETRAINING} holds no pretrained bundle; make it with `rllib-office quickstart --pretrain`"
        )
    meta = verify_bundle(folder)
    pre, ev = meta["pretraining"], meta.get("evaluation", {})
    cost = ""
    if "eval_final_usd_per_year" in ev:
        cost = (
            f"; its policy ${ev['eval_final_usd_per_year']:,.0f}/yr on {ev['scenario']} "
            f"(TOU ${ev['tou_usd_per_year']:,.0f}, the oracle ${ev['oracle_usd_per_year']:,.0f})"
        )
    return (
        f"{folder}: {pre['epochs']} epochs of {pre['experiment']!r} on the {pre['dataset']!r} dataset "
        f"(seed {pre['seed']}){cost}; sha256 {meta['sha256'][:12]}... checked. "
        f"Made by `{pre['command']}` and `{meta['made_by']}`."
    )


def _make_pretraining(run: Path) -> None:
    """The shipped pretraining made again: the `paper` dataset (if missing), `pretrain_sac` into
    `run` (resumed if interrupted), and its bundle over the package's."""
    from rllib_office.data.generate import generate_dataset
    from rllib_office.data.locate import dataset_location, has_dataset
    from rllib_office.orchestration.config.experiment import load_experiment
    from rllib_office.orchestration.training.pretrained import export_pretraining
    from rllib_office.orchestration.training.resolve import SUMMARY
    from rllib_office.orchestration.training.train import run_experiment
    from rllib_office.pretrained import SHIPPED_DIR

    exp = load_experiment(PRETRAINING)
    data = dataset_location(exp.pretrain.dataset)
    if not has_dataset(data):
        generate_dataset(exp.pretrain.dataset, data)
    if not (run / SUMMARY).exists():
        run_experiment(exp, run)
    export_pretraining(run, SHIPPED_DIR / PRETRAINING, remade_by="rllib-office quickstart --pretrain")


def resumed_text(sweep_dir: Path, trials: int) -> str:
    """What a rerun keeps of an earlier one in `sweep_dir` and what it still runs."""
    from rllib_office.orchestration.training.sweep import TRIAL_FILE

    finished = len(list(sweep_dir.glob(f"*/{TRIAL_FILE}")))
    runs = f"the {trials - finished} other trials (each from its last checkpoint, if any)" if finished < trials else ""
    return f"resuming {sweep_dir}: kept {finished} of {trials} finished trials; runs {runs or 'nothing more'}"
