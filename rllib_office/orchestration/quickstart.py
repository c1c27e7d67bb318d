"""The README's main job: an end-to-end reproduction in miniature on Ray's embedded cluster.

baselines of both scenarios -> a small offline dataset -> a short pretraining -> Online SAC
against Offline-Online SAC on the target office -> a table and a PNG of cost against real days.
Every step is the same library call the full experiments make; only the configs are the
`*_smoke.yaml` ones. Steps already finished in OUT are kept (a rerun resumes).
"""

from __future__ import annotations

import json
from pathlib import Path

import typer

from rllib_office.paths import CONFIG_DIR

EXPERIMENTS = CONFIG_DIR / "experiments"


def _step(text: str) -> None:
    typer.secho(f"\n== {text}", bold=True)


def run_quickstart(out: Path, num_cpus: int | None = None) -> Path:
    """Runs every step into `out`; returns the PNG."""
    from rllib_office.data.generate import generate_dataset
    from rllib_office.orchestration.experiment import load_experiment
    from rllib_office.orchestration.ray_setup import init_ray
    from rllib_office.orchestration.report_plot import plot_runs
    from rllib_office.orchestration.runs import SUMMARY, run_experiment
    from rllib_office.orchestration.tables import baselines_table
    from rllib_office.sim.baselines import all_baselines
    from rllib_office.sim.scenario import load_scenario

    out = out.resolve()
    _step("1/5 baselines (TOU, Flat, Oracle by exhaustive search)")
    for name in ("paper", "officelearn-2021"):
        s = load_scenario(name)
        typer.echo(baselines_table(s, all_baselines(s)))

    init_ray(num_cpus=num_cpus)
    data = out / "data" / "smoke"
    _step(f"2/5 offline dataset -> {data}")
    if not (data / "metadata.json").exists():
        generate_dataset("smoke", data)

    runs: dict[str, Path] = {}
    plan = [
        ("3/5 pretraining SAC offline", "pretrain_sac_smoke.yaml", {"pretrain": {"dataset": str(data)}}),
        ("4/5 Online SAC on the target office", "online_sac_smoke.yaml", {}),
        ("5/5 Offline-Online SAC from the pretrained weights", "offline_online_sac_smoke.yaml", None),
    ]
    for text, config, overrides in plan:
        if overrides is None:
            overrides = {"init_from": str(runs["pretrain_sac_smoke"])}
        exp = load_experiment(EXPERIMENTS / config, overrides)
        run_dir = out / exp.name
        _step(f"{text} -> {run_dir}")
        if not (run_dir / SUMMARY).exists():
            run_experiment(exp, run_dir)
        runs[exp.name] = run_dir

    online = {"Online SAC": runs["online_sac_smoke"], "Offline-Online SAC": runs["offline_online_sac_smoke"]}
    png = plot_runs(online, out / "cost_vs_real_days.png")
    _step("results (officelearn-2021, source: officelearn-2021)")
    typer.echo(f"{'controller':<22}{'real days':>10}{'sim. days':>11}{'deployed $/yr':>15}{'policy $/yr':>13}")
    for label, d in online.items():
        s = json.loads((d / SUMMARY).read_text())
        typer.echo(
            f"{label:<22}{s['real_days']:>10}{s['simulated_days']:>11,}{s['final_usd_per_year']:>15,.0f}"
            f"{s['eval_final_usd_per_year']:>13,.0f}"
        )
    s = json.loads((online["Online SAC"] / SUMMARY).read_text())
    typer.echo(f"{'TOU':<22}{'':>36}{s['tou_usd_per_year']:>13,.0f}")
    typer.echo(f"{'Oracle':<22}{'':>36}{s['oracle_usd_per_year']:>13,.0f}")
    typer.echo(f"\nplot: {png}")
    return png
