"""`rllib-office sweep`: one Ray Tune experiment of many trials, resumable, with every trial's
tables and summary in its own folder.

Layout of a sweep folder `OUT` (Ray Tune's experiment folder: `tune ls OUT` reads it):

    OUT/sweep.json                the validated sweep, its experiments and pretrain checkpoints
    OUT/pretrain/                 the pretraining run, when the sweep trains it (a run folder)
    OUT/SweepTrial_*/             one per trial: Tune's files and checkpoints, and, once it
                                  finished: experiment.json, days.parquet, evals.parquet,
                                  summary.json (scores, node, group), as a `train` run folder has
    OUT/trials.json               every trial: its group, seed, folder, node, status

A sweep killed mid-way resumes with `--resume`: finished trials are kept as they are, the others
continue from their last checkpoint (Tune's own restore).
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from rllib_office.errors import ConfigError, RunIncomplete
from rllib_office.orchestration.config.sweep import PRETRAIN_CHECKPOINT, SEED, ResolvedSweep

SWEEP_FILE, TRIALS_FILE = "sweep.json", "trials.json"
TRIAL_FILE = "trial.json"  # in each trial folder: its label, group and parameters
PRETRAINED_ON = "pretrained on"  # in a group label: the simulated days of its pretraining checkpoint


class SweepIncomplete(RunIncomplete):
    """Some trials errored or were interrupted (Ctrl-C): `--resume` continues them."""


def _pretrain_checkpoints(resolved: ResolvedSweep, out: Path, num_cpus: int | None) -> tuple[dict[str, str], str]:
    """Train (or reuse) the pretraining; returns {checkpoint name: path} and the final one's name."""
    from rllib_office.orchestration.config.experiment import Experiment
    from rllib_office.orchestration.training.train import SUMMARY, final_checkpoint, run_experiment

    p = resolved.sweep.pretrain
    run = Path(p.run).resolve() if p.run else out / "pretrain"
    if not (run / SUMMARY).exists():
        run_experiment(Experiment.model_validate(resolved.pretrain), run, num_cpus=num_cpus)
    summary = json.loads((run / SUMMARY).read_text())
    final = final_checkpoint(run)
    every = [Path(c) for c in summary.get("checkpoints") or [str(final)]]
    if p.checkpoints == "final":
        chosen = [final]
    else:
        if p.checkpoints > len(every):
            raise ConfigError(f"pretrain.checkpoints: {p.checkpoints} asked, {run} has {len(every)}")
        chosen = evenly_spaced(every, p.checkpoints)
    return {c.name: str(c) for c in chosen}, final.name


def make_missing_datasets(resolved: ResolvedSweep, progress: bool = True) -> list[Path]:
    """Generate every named dataset the sweep's pretraining needs and does not find (one line
    says so); a dataset given as a path must exist already (load_sweep checked)."""
    from rllib_office.data.generate import generate_dataset
    from rllib_office.data.locate import dataset_name, has_dataset
    from rllib_office.orchestration.config.experiment import Experiment
    from rllib_office.orchestration.training.train import SUMMARY

    p = resolved.sweep.pretrain
    wanted = [] if p is None or (p.run and (Path(p.run) / SUMMARY).exists()) else [resolved.pretrain]
    wanted += [e for e in resolved.experiments.values() if e.get("pretrain")]
    made = []
    for data in wanted:
        exp = Experiment.model_validate(data)
        path, name = exp.pretrain.dataset_path(), dataset_name(exp.pretrain.dataset)
        if name is not None and not has_dataset(path) and path not in made:
            print(f"dataset {name!r} is missing: making it in {path} (`rllib-office dataset generate {name}`)")
            generate_dataset(name, path, progress=progress)
            made.append(path)
    return made


def evenly_spaced(checkpoints: list[Path], n: int) -> list[Path]:
    """n of a run's checkpoints (oldest first), evenly spaced, the last one included: the
    ablation's pretraining stages (4 of 8 are the 2nd, 4th, 6th and 8th)."""
    return [checkpoints[round((i + 1) * len(checkpoints) / n) - 1] for i in range(n)]


def group_label(label: str, varied: dict[str, Any], pretrained_on: int | None = None) -> str:
    """A trial's group in tables and plots: its label, then `field=value` per varied parameter
    (values keep any `=` of their own), then the simulated days of its pretraining checkpoint."""
    items = dict(varied)
    if pretrained_on is not None:
        items[PRETRAINED_ON] = f"{pretrained_on:,} days"
    parts = [f"{k} {v}" if k == PRETRAINED_ON else f"{k}={v}" for k, v in sorted(items.items())]
    return ", ".join([label, *parts])


def param_space(resolved: ResolvedSweep, checkpoint_names: list[str]) -> dict[str, Any]:
    """Tune's param space: the experiment, the grid's dimensions, the samples, the checkpoints."""
    from ray import tune

    sweep = resolved.sweep
    space: dict[str, Any] = {"experiment": tune.grid_search(list(resolved.experiments))}
    space.update({k: tune.grid_search(list(v)) for k, v in sweep.grid.items()})
    space.update({k: d.tune_domain() for k, d in sweep.sample.items()})
    if len(checkpoint_names) > 1:
        space[PRETRAIN_CHECKPOINT] = tune.grid_search(checkpoint_names)
    return space


def _trial_resources(constants: dict[str, Any]):
    """Per trial: `resources_per_trial` for the controller, one CPU more per remote env runner."""
    from rllib_office.orchestration.training.trial import SweepConstants, trial_resources

    c = SweepConstants.model_validate(constants)
    r = c.resolved.sweep.resources_per_trial
    return lambda config: trial_resources(c.trial_experiment(config), r.cpu, r.gpu)


def _to_keep(resolved: ResolvedSweep) -> int | None:
    """Checkpoints each trial keeps: the most any of the sweep's experiments asks for."""
    from rllib_office.orchestration.config.experiment import Experiment
    from rllib_office.orchestration.training.train import checkpoints_to_keep

    keep = [checkpoints_to_keep(Experiment.model_validate(e)) for e in resolved.experiments.values()]
    return None if None in keep else max(keep)


def _what_runs(resolved: dict[str, Any]) -> dict[str, Any]:
    """A saved sweep without what changes no trial: its file's path and its words."""
    words = {"description": None, "expect": None}
    return {**resolved, "source": None, "sweep": {**resolved["sweep"], **words}}


def run_sweep(
    resolved: ResolvedSweep,
    out: Path,
    *,
    resume: bool = False,
    num_cpus: int | None = None,
    progress: bool = True,
) -> list[dict[str, Any]]:
    """Run (or resume) the sweep into `out`; returns the trials' index (trials.json)."""
    from ray import tune

    from rllib_office.orchestration.training.train import progress_callback
    from rllib_office.orchestration.training.trial import SweepConstants, SweepTrial
    from rllib_office.orchestration.training.tune_files import repair_torn_lines
    from rllib_office.ray_setup import init_ray
    from rllib_office.rl.sac import REAL_DAYS

    out = out.resolve()
    saved = out / SWEEP_FILE
    if saved.exists() and not resume:
        raise ConfigError(f"--out: {out} holds a sweep already; pass --resume to continue it, or choose another folder")
    if saved.exists():
        before = json.loads(saved.read_text())["resolved"]
        if _what_runs(before) != _what_runs(resolved.model_dump(mode="json")):
            raise ConfigError(f"--resume: {out} holds a sweep of another config; choose another folder")
    out.mkdir(parents=True, exist_ok=True)
    init_ray(num_cpus=num_cpus)
    make_missing_datasets(resolved, progress)
    checkpoints, final = ({}, None) if resolved.sweep.pretrain is None else _pretrain_checkpoints(resolved, out, None)
    constants = SweepConstants(resolved=resolved, checkpoints=checkpoints, final_checkpoint=final)
    saved.write_text(json.dumps(constants.model_dump(mode="json"), indent=2))

    plain = constants.model_dump(mode="json")
    trainable = tune.with_resources(tune.with_parameters(SweepTrial, constants=plain), _trial_resources(plain))
    label = f"sweep {resolved.sweep.name} ({resolved.trials} trials, real days)"
    callbacks = [progress_callback(resolved.real_days, "day", REAL_DAYS, label)] if progress else []
    if tune.Tuner.can_restore(out):
        repair_torn_lines(out)  # a SIGKILL can tear a trial's last result line; Tune would append to it
        tuner = tune.Tuner.restore(str(out), trainable=trainable, resume_errored=True)
    else:
        run_config = tune.RunConfig(
            name=out.name,
            storage_path=str(out.parent),
            checkpoint_config=tune.CheckpointConfig(checkpoint_at_end=True, num_to_keep=_to_keep(resolved)),
            failure_config=tune.FailureConfig(max_failures=0),
            verbose=0,
            callbacks=callbacks,
        )
        tune_config = tune.TuneConfig(
            num_samples=resolved.sweep.num_samples, max_concurrent_trials=resolved.sweep.max_concurrent_trials
        )
        space = param_space(resolved, list(checkpoints) if resolved.sweep.pretrain else [])
        tuner = tune.Tuner(trainable, param_space=space, tune_config=tune_config, run_config=run_config)
    grid = tuner.fit()
    return write_trials(constants, grid, out)


def write_trials(constants: Any, grid: Any, out: Path) -> list[dict[str, Any]]:
    """Each finished trial's tables and summary into its folder; the index into trials.json."""
    from rllib_office.orchestration.training.train import finish_run
    from rllib_office.orchestration.training.trial import NODE_ID, NODE_IP
    from rllib_office.rl.sac import COUNTS_FILE, SIMULATED_DAYS

    index, errors = [], []
    for result in grid:
        trial_dir = Path(result.path)
        if result.config is None:  # its actor died in setup: Tune kept no config (--resume retries it)
            errors.append(f"{trial_dir.name}: {result.error}")
            index.append({"trial": trial_dir.name, "status": "error"})
            continue
        params = {k: v for k, v in result.config.items()}
        exp = constants.trial_experiment(params)
        label = constants.resolved.labels[params["experiment"]]
        varied = {k: v for k, v in params.items() if k not in ("experiment", SEED)}
        pretrained_on = None
        if PRETRAIN_CHECKPOINT in varied:  # named by what it learned from: its simulated days
            ckpt = Path(constants.checkpoints[varied.pop(PRETRAIN_CHECKPOINT)])
            pretrained_on = json.loads((ckpt / COUNTS_FILE).read_text())[SIMULATED_DAYS]
        group = group_label(label, varied, pretrained_on)
        row = {
            "trial": trial_dir.name,
            "experiment": params["experiment"],
            "label": label,
            "group": group,
            "seed": exp.seed,
            "params": params,
            NODE_ID: result.metrics.get(NODE_ID),
            NODE_IP: result.metrics.get(NODE_IP),
            "status": "error" if result.error else "finished" if result.metrics.get("done") else "unfinished",
        }
        if row["status"] != "finished" or result.checkpoint is None:
            errors.append(f"{trial_dir.name}: {result.error or row['status']}")
        else:
            (trial_dir / "experiment.json").write_text(json.dumps(exp.model_dump(mode="json"), indent=2))
            wall = float(result.metrics.get("time_total_s", 0.0))
            keep = {k: row[k] for k in ("trial", "label", "group", "params", NODE_ID, NODE_IP)}
            finish_run(exp, trial_dir, Path(result.checkpoint.path), wall, keep)
            (trial_dir / TRIAL_FILE).write_text(json.dumps(row, indent=2))
        index.append(row)
    (out / TRIALS_FILE).write_text(json.dumps(index, indent=2))
    if errors:
        n = f"{len(errors)} of {len(index)}"
        raise SweepIncomplete(f"{n} trials did not finish (continue with --resume): {errors[0]}")
    return index
