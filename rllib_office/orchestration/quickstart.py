"""The README's main job: an end-to-end reproduction in miniature on Ray's embedded cluster.

baselines of both scenarios -> the `quickstart` dataset (offline_data/quickstart) -> the
`quickstart` sweep (a short pretraining, then Online against Offline-Online SAC, 3 seeds each,
3,000 real days) -> the report (PNGs and results.md beside the paper's figures, and what a good
run shows: the sweep's `expect:`). Every step is the same library call the full reproduction
makes (`rllib-office sweep paper_figure`); only the configs are small. A rerun resumes: the
dataset, the pretraining and finished trials are kept, and it says so. It sits above both
training/ (the sweep) and report/ (what the sweep showed), which never import each other upward.
"""

from __future__ import annotations

import json
import time
from pathlib import Path

import typer

SWEEP = "quickstart"  # tune_configs/sweeps/quickstart.yaml


def _step(text: str) -> None:
    typer.secho(f"\n== {text}", bold=True)


def run_quickstart(out: Path, num_cpus: int | None = None) -> Path:
    """Runs every step into `out`; returns the report folder."""
    from rllib_office.data.generate import generate_dataset
    from rllib_office.data.locate import dataset_location, has_dataset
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
    for name in ("paper", "officelearn-2021"):
        s = load_scenario(name)
        typer.echo(baselines_table(s, all_baselines(s)))

    resolved = load_sweep(SWEEP)  # validated before Ray starts
    dataset = resolved.pretrain["pretrain"]["dataset"]  # the sweep's YAML names it (one home)
    init_ray(num_cpus=num_cpus)
    data = dataset_location(dataset)
    _step(f"2/4 offline dataset {dataset!r} -> {data}")
    if has_dataset(data):
        typer.echo(f"kept: the dataset already in {data} (delete the folder to make it again)")
    else:
        generate_dataset(dataset, data)

    sweep_dir = out / "sweep"
    resume = (sweep_dir / SWEEP_FILE).exists()
    _step(
        f"3/4 sweep {SWEEP!r}: pretraining, then {resolved.trials} trials "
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


def resumed_text(sweep_dir: Path, trials: int) -> str:
    """What a rerun keeps of an earlier one in `sweep_dir` and what it still runs."""
    from rllib_office.orchestration.training.resolve import SUMMARY
    from rllib_office.orchestration.training.sweep import TRIAL_FILE

    finished = len(list(sweep_dir.glob(f"*/{TRIAL_FILE}")))
    pretrained = (sweep_dir / "pretrain" / SUMMARY).exists()
    kept = [f"the pretraining in {sweep_dir / 'pretrain'}"] if pretrained else []
    kept.append(f"{finished} of {trials} finished trials")
    runs = [] if pretrained else ["the pretraining (from its last checkpoint, if any)"]
    if finished < trials:
        runs.append(f"the {trials - finished} other trials (each from its last checkpoint, if any)")
    return f"resuming {sweep_dir}: kept {', '.join(kept)}; runs {' and '.join(runs) or 'nothing more'}"
