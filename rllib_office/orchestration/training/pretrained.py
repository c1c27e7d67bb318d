"""A finished pretraining made into a pretrained bundle (rllib_office.pretrained.bundle): the
weights a fine-tuning starts from, as data that loads without unpickling code, with what made
them beside. `rllib-office export-weights RUN OUT` writes one; the package's own
(rllib_office/pretrained/pretrain_sac) is `rllib-office quickstart --pretrain`'s."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from rllib_office.control.tables import COUNTS_FILE
from rllib_office.errors import ConfigError
from rllib_office.orchestration.training.resolve import EXPERIMENT_FILE, SUMMARY, final_checkpoint_ref

EVALUATION = ("scenario", "eval_final_usd_per_year", "tou_usd_per_year", "oracle_usd_per_year")


def export_pretraining(run: str | Path, out: Path, remade_by: str | None = None) -> dict[str, Any]:
    """Writes the bundle of the finished pretraining run folder `run` into `out`; returns its
    bundle.json. `remade_by`: the command that makes this bundle again from nothing (kept in
    bundle.json, printed if its sha256 ever fails)."""
    from rllib_office.pretrained.bundle import write_bundle
    from rllib_office.rl.initial_weights import checkpoint_weights

    run_dir = Path(run).expanduser().resolve()
    summary_file, experiment_file = run_dir / SUMMARY, run_dir / EXPERIMENT_FILE
    if not summary_file.exists() or not experiment_file.exists():
        raise ConfigError(f"RUN: {str(run_dir)!r} is not a finished run (no {SUMMARY} or {EXPERIMENT_FILE})")
    experiment = json.loads(experiment_file.read_text())
    if experiment.get("pretrain") is None:
        raise ConfigError(f"RUN: {str(run_dir)!r} is a {experiment.get('kind')!r} run, not a pretraining")
    summary = json.loads(summary_file.read_text())
    ckpt = Path(final_checkpoint_ref(run_dir, field="RUN"))
    weights, log_alpha = checkpoint_weights(ckpt)
    about = {
        "made_by": remade_by or f"rllib-office export-weights {run} {out}",
        "pretraining": {
            "command": f"rllib-office train {experiment['name']} --out RUN",
            "experiment": experiment["name"],
            "dataset": experiment["pretrain"]["dataset"],
            "epochs": experiment["pretrain"]["epochs"],
            "seed": experiment["seed"],
            "checkpoint": ckpt.name,
        },
        "evaluation": {k: summary[k] for k in EVALUATION if k in summary},  # its policy on the target office
    }
    return write_bundle(out, weights, log_alpha, about, keep=[experiment_file, ckpt / COUNTS_FILE])
