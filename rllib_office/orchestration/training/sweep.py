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
from rllib_office.orchestration.config.experiment import Experiment
from rllib_office.orchestration.config.sweep import PRETRAIN_CHECKPOINT, SEED, ResolvedSweep
from rllib_office.orchestration.training.resolve import EXPERIMENT_FILE, SUMMARY, RunInputs
from rllib_office.storage import Location, StorageUnavailable, base_name, parent_ref

SWEEP_FILE, TRIALS_FILE = "sweep.json", "trials.json"
TRIAL_FILE = "trial.json"  # in each trial folder: its label, group and parameters
PRETRAINED_ON = "pretrained on"  # in a group label: the simulated days of its pretraining checkpoint


class SweepIncomplete(RunIncomplete):
    """Some trials errored or were interrupted (Ctrl-C): `--resume` continues them."""


def _pretrain_checkpoints(
    resolved: ResolvedSweep, out: Location, inputs: RunInputs, num_cpus: int | None, tensorboard: bool = False
) -> tuple[dict[str, str], str]:
    """Train (or reuse) the pretraining; returns {checkpoint name: where it is} (a path, or a URI
    any node can read) and the final one's name."""
    from rllib_office.orchestration.training.resolve import final_checkpoint_ref
    from rllib_office.orchestration.training.train import run_experiment
    from rllib_office.storage import exists, local_copy

    p = resolved.sweep.pretrain
    run = p.run if p.run else out.child("pretrain").ref
    if not exists(f"{run}/{SUMMARY}"):
        pre = Experiment.model_validate(resolved.pretrain)
        run_experiment(pre, run, num_cpus=num_cpus, tensorboard=tensorboard, inputs=inputs)
    summary = json.loads(local_copy(f"{run}/{SUMMARY}").read_text())
    final_checkpoint_ref(run)  # it is there (or one line names what is missing); nothing copied
    final = summary["checkpoint"]
    every = summary.get("checkpoints") or [final]
    if p.checkpoints == "final":
        chosen = [final]
    else:
        if p.checkpoints > len(every):
            raise ConfigError(f"pretrain.checkpoints: {p.checkpoints} asked, {run} has {len(every)}")
        chosen = evenly_spaced(every, p.checkpoints)
    return {base_name(c): c for c in chosen}, base_name(final)


def make_missing_datasets(resolved: ResolvedSweep, progress: bool = True) -> list[Path]:
    """Generate every named dataset the sweep's pretraining needs and does not find (one line
    says so); a dataset given as a path must exist already (load_sweep checked)."""
    from rllib_office.data.generate import generate_dataset
    from rllib_office.data.locate import dataset_location, dataset_name, has_dataset

    p = resolved.sweep.pretrain
    wanted = [] if p is None or (p.run and (Path(p.run) / SUMMARY).exists()) else [resolved.pretrain]
    wanted += [e for e in resolved.experiments.values() if e.get("pretrain")]
    made = []
    for data in wanted:
        exp = Experiment.model_validate(data)
        path, name = dataset_location(exp.pretrain.dataset), dataset_name(exp.pretrain.dataset)
        if name is not None and not has_dataset(path) and path not in made:
            print(f"dataset {name!r} is missing: making it in {path} (`rllib-office dataset generate {name}`)")
            try:
                generate_dataset(name, path, progress=progress)
            except ConfigError:
                if not has_dataset(path):
                    raise
                # Another run on this machine made the same named dataset meanwhile (generation is
                # seeded: the same rows); use that one.
                print(f"dataset {name!r} was made meanwhile by another run: using it")
            made.append(path)
    return made


def evenly_spaced(checkpoints: list[str], n: int) -> list[str]:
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
    from rllib_office.orchestration.training.schedule import checkpoints_to_keep

    keep = [checkpoints_to_keep(Experiment.model_validate(e)) for e in resolved.experiments.values()]
    return None if None in keep else max(keep)


def _what_runs(resolved: dict[str, Any]) -> dict[str, Any]:
    """A saved sweep without what changes no trial: its file's path and its words."""
    words = {"description": None, "expect": None, "max_failures": None}  # a resume keeps Tune's saved policy
    return {**resolved, "source": None, "sweep": {**resolved["sweep"], **words}}


def run_sweep(
    resolved: ResolvedSweep,
    out: str | Path,
    *,
    resume: bool = False,
    num_cpus: int | None = None,
    progress: bool = True,
    tensorboard: bool = False,
) -> list[dict[str, Any]]:
    """Run (or resume) the sweep into `out`, a folder or a storage URI; returns the trials'
    index (trials.json). `tensorboard`: the trials also write TensorBoard's event files.

    The run folders and datasets the sweep names are resolved first, before Ray starts (a
    missing one fails in one line; a named dataset the sweep makes may be missing); the
    datasets it makes and its pretraining's checkpoints are added once they exist, so the
    trials get everything they read as values."""
    from ray import tune

    from rllib_office.control.tables import REAL_DAYS
    from rllib_office.orchestration.training.faults import failure_config
    from rllib_office.orchestration.training.loggers import tune_loggers
    from rllib_office.orchestration.training.train import progress_callback
    from rllib_office.orchestration.training.trial import SweepConstants, SweepTrial
    from rllib_office.orchestration.training.tune_files import repair_torn_lines
    from rllib_office.ray_setup import init_ray
    from rllib_office.storage import location

    first = [Experiment.model_validate(resolved.pretrain)] if resolved.pretrain else resolved.every_experiment()
    inputs = RunInputs().adding(first, makeable=True)
    loc = location(out)
    loc.pull()  # a URI's sweep so far (sweep.json, finished trials' tables) into this machine's mirror
    saved = loc.local / SWEEP_FILE
    if saved.exists() and not resume:
        raise ConfigError(
            f"--out: {loc.ref} holds a sweep already; pass --resume to continue it, or choose another folder"
        )
    if saved.exists():
        before = json.loads(saved.read_text())["resolved"]
        if _what_runs(before) != _what_runs(resolved.model_dump(mode="json")):
            raise ConfigError(f"--resume: {loc.ref} holds a sweep of another config; choose another folder")
    loc.local.mkdir(parents=True, exist_ok=True)
    init_ray(num_cpus=num_cpus)
    make_missing_datasets(resolved, progress)
    checkpoints, final = {}, None
    if resolved.sweep.pretrain is not None:
        checkpoints, final = _pretrain_checkpoints(resolved, loc, inputs, None, tensorboard)
    inputs = inputs.adding(resolved.every_experiment(checkpoints.values()))  # what the trials read
    constants = SweepConstants(resolved=resolved, checkpoints=checkpoints, final_checkpoint=final, inputs=inputs)
    saved.write_text(json.dumps(constants.model_dump(mode="json"), indent=2))

    plain = constants.model_dump(mode="json")
    trainable = tune.with_resources(tune.with_parameters(SweepTrial, constants=plain), _trial_resources(plain))
    label = f"sweep {resolved.sweep.name} ({resolved.trials} trials, real days)"
    callbacks = tune_loggers(tensorboard)
    if progress:
        callbacks.append(progress_callback(resolved.real_days, "day", REAL_DAYS, label, dict(resolved.labels)))
    try:
        if tune.Tuner.can_restore(loc.tune_path):
            if loc.uri is None:
                repair_torn_lines(loc.local)  # a SIGKILL can tear a trial's last result line; Tune would append to it
            tuner = tune.Tuner.restore(loc.tune_path, trainable=trainable, resume_errored=True)
        else:
            run_config = tune.RunConfig(
                name=base_name(loc.ref),
                storage_path=parent_ref(loc.ref),
                checkpoint_config=tune.CheckpointConfig(checkpoint_at_end=True, num_to_keep=_to_keep(resolved)),
                failure_config=failure_config(resolved.sweep.max_failures),
                verbose=0,
                callbacks=callbacks,
            )
            tune_config = tune.TuneConfig(
                num_samples=resolved.sweep.num_samples, max_concurrent_trials=resolved.sweep.max_concurrent_trials
            )
            space = param_space(resolved, list(checkpoints) if resolved.sweep.pretrain else [])
            tuner = tune.Tuner(trainable, param_space=space, tune_config=tune_config, run_config=run_config)
        grid = tuner.fit()
        return write_trials(constants, grid, loc)
    finally:
        try:
            loc.push()  # what this machine wrote (sweep.json, finished trials' tables) to the URI
        except StorageUnavailable as exc:  # the checkpoints are in the bucket: a resume writes the tables again
            raise SweepIncomplete(f"{exc}; once it answers, continue with --resume") from None


def write_trials(constants: Any, grid: Any, out: Location) -> list[dict[str, Any]]:
    """Each finished trial's tables and summary into its folder; the index into trials.json."""
    from rllib_office.control.tables import COUNTS_FILE, SIMULATED_DAYS
    from rllib_office.orchestration.training.faults import RESTORE, restore_line, restore_record
    from rllib_office.orchestration.training.train import finish_run
    from rllib_office.orchestration.training.trial import NODE_ID, NODE_IP
    from rllib_office.storage import local_copy

    index, errors = [], []
    for result in grid:
        trial_dir = out.local / base_name(result.path)  # Tune's trial folder, or its mirror for a URI
        trial_dir.mkdir(parents=True, exist_ok=True)
        if result.config is None:  # its actor died in setup: Tune kept no config (--resume retries it)
            errors.append(f"{trial_dir.name}: {result.error}")
            index.append({"trial": trial_dir.name, "status": "error"})
            continue
        params = {k: v for k, v in result.config.items()}
        run = constants.trial_run(params)
        exp = run.experiment
        label = constants.resolved.labels[params["experiment"]]
        varied = {k: v for k, v in params.items() if k not in ("experiment", SEED)}
        pretrained_on = None
        if PRETRAIN_CHECKPOINT in varied:  # named by what it learned from: its simulated days
            ckpt = local_copy(constants.checkpoints[varied.pop(PRETRAIN_CHECKPOINT)])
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
            RESTORE: restore_record(result.metrics, NODE_ID),
            "status": "error" if result.error else "finished" if result.metrics.get("done") else "unfinished",
        }
        if row["status"] != "finished" or result.checkpoint is None:
            errors.append(f"{trial_dir.name}: {result.error or row['status']}")
        else:
            (trial_dir / EXPERIMENT_FILE).write_text(json.dumps(exp.model_dump(mode="json"), indent=2))
            wall = float(result.metrics.get("time_total_s", 0.0))
            keep = {k: row[k] for k in ("trial", "label", "group", "params", NODE_ID, NODE_IP, RESTORE)}
            ckpt = out.uri_for(result.checkpoint.path) if out.uri else result.checkpoint.path
            finish_run(run, trial_dir, local_copy(ckpt), wall, {**keep, "checkpoint": ckpt})
            (trial_dir / TRIAL_FILE).write_text(json.dumps(row, indent=2))
        if row[RESTORE]:
            print(restore_line(row["trial"], row[RESTORE]))
        index.append(row)
    (out.local / TRIALS_FILE).write_text(json.dumps(index, indent=2))
    if errors:
        n = f"{len(errors)} of {len(index)}"
        raise SweepIncomplete(f"{n} trials did not finish (continue with --resume): {errors[0]}")
    return index
