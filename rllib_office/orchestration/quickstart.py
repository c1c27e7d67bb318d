"""The README's main job: an end-to-end reproduction in miniature on Ray's embedded cluster.

baselines of both scenarios -> a small offline dataset -> the `quickstart` sweep (a short
pretraining, then Online against Offline-Online SAC, 2 seeds each) -> the report (PNGs and
results.md beside the paper's figures). Every step is the same library call the full
reproduction makes (`rllib-office sweep paper_figure`); only the configs are small. A rerun
resumes: the dataset and finished trials are kept.
"""

from __future__ import annotations

import time
from pathlib import Path

import typer

SWEEP = "quickstart"
DATASET = "quickstart"


def _step(text: str) -> None:
    typer.secho(f"\n== {text}", bold=True)


def run_quickstart(out: Path, num_cpus: int | None = None) -> Path:
    """Runs every step into `out`; returns the report folder."""
    from rllib_office.data.generate import generate_dataset
    from rllib_office.orchestration.report import build_report
    from rllib_office.orchestration.sweep_config import load_sweep
    from rllib_office.orchestration.sweeps import SWEEP_FILE, run_sweep
    from rllib_office.orchestration.tables import baselines_table
    from rllib_office.ray_setup import init_ray
    from rllib_office.sim.baselines import all_baselines
    from rllib_office.sim.scenario import load_scenario

    start = time.time()
    out = out.resolve()
    _step("1/4 baselines (TOU, Flat, Oracle by exhaustive search)")
    for name in ("paper", "officelearn-2021"):
        s = load_scenario(name)
        typer.echo(baselines_table(s, all_baselines(s)))

    init_ray(num_cpus=num_cpus)
    data = out / "data" / DATASET
    _step(f"2/4 offline dataset -> {data}")
    if not (data / "metadata.json").exists():
        generate_dataset(DATASET, data)

    sweep_dir = out / "sweep"
    resolved = load_sweep(SWEEP, {"pretrain": {"overrides": {"pretrain": {"dataset": str(data)}}}})
    _step(
        f"3/4 sweep {SWEEP!r}: pretraining, then {resolved.trials} trials "
        f"({', '.join(resolved.labels.values())}; {resolved.real_days:,} real days in all) -> {sweep_dir}"
    )
    run_sweep(resolved, sweep_dir, resume=(sweep_dir / SWEEP_FILE).exists())

    _step(f"4/4 report -> {sweep_dir / 'report'}")
    report = build_report(sweep_dir)
    typer.echo((report / "results.md").read_text())
    typer.echo(f"plots: {', '.join(str(p) for p in sorted(report.glob('*.png')))}")
    typer.echo(f"quickstart done in {time.time() - start:.0f} s")
    return report
