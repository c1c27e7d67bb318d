"""One training run on Ray Tune: start or resume it, show progress, write its tables and summary.

Layout of a run folder `DIR` (`rllib-office train CONFIG --out DIR`):

    DIR/experiment.json   the validated experiment config
    DIR/tune/NAME/        Ray Tune's experiment folder (trials, checkpoints; `tune ls` reads it)
    DIR/days.parquet      every real day deployed (rllib_office.control.tables.DAY_COLUMNS)
    DIR/evals.parquet     every evaluation of the deterministic policy (same columns)
    DIR/summary.json      the scores (rllib_office.orchestration.scoring) and the checkpoints
    DIR/planning_model/   DAgger runs: the planning model (rllib_office.planning.model), from the final checkpoint
    DIR/planning_ensemble/  Reverse DAgger runs: the online ensemble's members and its tracked-error
                          records (errors.json; rllib_office.planning.ensemble), from the final checkpoint
"""

from __future__ import annotations

import json
import shutil
import time
from pathlib import Path
from typing import Any

from rllib_office.errors import ConfigError, RunIncomplete
from rllib_office.orchestration.config.experiment import Experiment
from rllib_office.orchestration.training.resolve import (
    EXPERIMENT_FILE,
    SUMMARY,
    ResolvedExperiment,
    RunInputs,
    local_checkpoint,
)


def trial_label(config: dict[str, Any], labels: dict[str, str]) -> str:
    """A sweep trial as its progress bar names it: the experiment's label, the varied fields,
    the seed (`Offline-Online SAC, online.offline_fraction=0.35, seed 2`), not Tune's trial id."""
    varied = [f"{k}={v}" for k, v in sorted(config.items()) if k not in ("experiment", "seed")]
    seed = [f"seed {config['seed']}"] if "seed" in config else []
    return ", ".join([labels.get(config.get("experiment", ""), str(config.get("experiment"))), *varied, *seed])


def progress_callback(total: int, unit: str, key: str, desc: str, labels: dict[str, str] | None = None):
    """A Tune callback drawing a bar labelled `desc` over real days (online) or simulated days
    (pretraining); a sweep's bar also names the trial whose evaluation it shows, by its label
    and seed when `labels` (experiment name -> label) is given.

    Tune pickles its callbacks with the experiment state, so the bar is made lazily in the
    process that draws it and never pickled: a resumed run draws a fresh one.
    """
    from ray.tune import Callback

    class ProgressCallback(Callback):
        def __init__(self) -> None:
            self.bar = None
            self.done: dict[str, int] = {}  # trial id -> its count (a sweep runs several trials)

        def __getstate__(self) -> dict:
            return {**self.__dict__, "bar": None}

        def on_trial_result(self, iteration: int, trials: list, trial: Any, result: dict, **info: Any) -> None:
            self.done[trial.trial_id] = int(result.get(key, 0))
            if self.bar is None:
                # A resumed sweep's finished trials report nothing more: count them from the
                # results Tune restored with them, so the bar starts where the sweep stands.
                for t in trials:
                    if t.status == "TERMINATED" and t.last_result and t.trial_id not in self.done:
                        self.done[t.trial_id] = int(t.last_result.get(key, 0))
                from rllib_office.progress import progress_bar

                # The first report starts the bar where it stands (a resumed run, DAgger's
                # planning-model data days), so the rate counts only days trained from here.
                self.bar = progress_bar(total, desc, unit, initial=sum(self.done.values()), smoothing=0.1)
            cost = result.get("eval_cost_usd_per_day")
            if cost is not None and cost == cost:  # NaN: no evaluation this iteration
                name = trial_label(trial.config, labels) if labels and "experiment" in trial.config else str(trial)
                shown = {"trial": name} if len(self.done) > 1 else {}
                self.bar.set_postfix(**shown, eval_usd_per_day=f"{cost:.2f}", refresh=False)
            self.bar.update(max(0, sum(self.done.values()) - self.bar.n))  # redraws, as often as the bar allows

        def on_experiment_end(self, trials: list, **info: Any) -> None:
            if self.bar is not None:
                self.bar.close()

    return ProgressCallback()


def run_experiment(
    exp: Experiment,
    out: str | Path,
    *,
    num_cpus: int | None = None,
    progress: bool = True,
    tensorboard: bool = False,
    inputs: RunInputs | None = None,
) -> dict:
    """Train one experiment into `out`, a folder or a storage URI (resuming an interrupted run
    there); returns the summary. `tensorboard`: also write TensorBoard's event files (a new
    run's choice; a resumed one keeps its first start's loggers). `inputs`: what a caller (a
    sweep) resolved already; the rest is resolved here first."""
    from ray import tune

    from rllib_office.orchestration.training.faults import RESTORE, failure_config, restore_line, restore_record
    from rllib_office.orchestration.training.loggers import tune_loggers
    from rllib_office.orchestration.training.schedule import checkpoints_to_keep, schedule
    from rllib_office.orchestration.training.trial import NODE_ID, TrainTrial, trial_resources
    from rllib_office.orchestration.training.tune_files import repair_torn_lines
    from rllib_office.ray_setup import init_ray
    from rllib_office.storage import local_copy, location

    # A missing or unfinished init_from, a missing dataset: one line, before anything is written or Ray starts.
    run = (inputs or RunInputs()).adding([exp]).of(exp)
    loc = location(out)
    loc.pull()  # a URI's run so far (its experiment.json) into this machine's mirror
    local = loc.local
    local.mkdir(parents=True, exist_ok=True)
    saved = local / EXPERIMENT_FILE
    if saved.exists() and _what_runs(json.loads(saved.read_text())) != _what_runs(exp.model_dump(mode="json")):
        raise ConfigError(f"--out: {loc.ref} holds a run of another config; choose another folder")
    saved.write_text(json.dumps(exp.model_dump(mode="json"), indent=2))

    # The trial stops itself at the schedule's end and asks for its checkpoints (as a sweep's do).
    trainable = tune.with_resources(
        tune.with_parameters(TrainTrial, run=run.model_dump(mode="json")), trial_resources(exp)
    )
    s = schedule(run)
    total, key, unit = s.total, s.progress_key, s.unit

    init_ray(num_cpus=num_cpus)
    storage = loc.child("tune")
    callbacks = tune_loggers(tensorboard)
    if progress:
        callbacks.append(progress_callback(total, unit, key, _bar_label(exp)))
    run_config = tune.RunConfig(
        name=exp.name,
        storage_path=storage.tune_path,
        checkpoint_config=tune.CheckpointConfig(checkpoint_at_end=True, num_to_keep=checkpoints_to_keep(exp)),
        failure_config=failure_config(exp.max_failures),
        verbose=0,
        callbacks=callbacks,
    )
    start = time.time()
    path = storage.child(exp.name)
    try:
        if tune.Tuner.can_restore(path.tune_path):
            if path.uri is None:
                repair_torn_lines(path.local)  # a SIGKILL can tear the last result line; Tune would append to it
            tuner = tune.Tuner.restore(path.tune_path, trainable=trainable, resume_errored=True)
        else:
            tuner = tune.Tuner(trainable, run_config=run_config)
        results = tuner.fit()
    finally:
        _push(loc)  # experiment.json at least, so the URI names its config even if this stops here
    result = results[0]
    if result.error:
        raise result.error
    reached = int(result.metrics.get(s.key, 0)) if result.metrics else 0
    if reached < s.stop_at:  # Tune returns from fit() on Ctrl-C too: this run is not finished
        raise RunIncomplete(
            f"{loc.ref}: stopped at {s.key} {reached:,} of {s.stop_at:,}; run the same command again to resume"
        )

    def ref(fs_path: str) -> str:  # a checkpoint as summaries name it: a URI, or a local path
        return path.uri_for(fs_path) if path.uri else str(Path(fs_path))

    ckpt = ref(result.checkpoint.path)
    wall = float(result.metrics.get("time_total_s", time.time() - start))  # all sessions of a resumed run
    checkpoints = sorted(ref(c.path) for c, _ in result.best_checkpoints) if result.best_checkpoints else []
    restored = restore_record(result.metrics, NODE_ID)
    if restored:
        print(restore_line(exp.name, restored))
    extra = {"checkpoint": ckpt, "checkpoints": checkpoints, "tune_experiment": path.ref, RESTORE: restored}
    summary = finish_run(run, local, local_copy(ckpt), wall, extra)
    _push(loc)
    return summary


def _push(loc: Any) -> None:
    """The run folder's mirror to its URI; storage that stays away: one line saying what to run."""
    from rllib_office.storage import StorageUnavailable

    try:
        loc.push()
    except StorageUnavailable as exc:  # the checkpoints are in the bucket: the same command writes the tables again
        raise RunIncomplete(f"{exc}; once it answers, run the same command again to finish") from None


def _what_runs(saved: dict[str, Any]) -> dict[str, Any]:
    """An experiment without what changes no day: its fault policy (a resume keeps Tune's saved
    one) and its scoring (read from the tables once the run ends: a resumed run is scored as the
    experiment now says)."""
    return {k: v for k, v in saved.items() if k not in ("max_failures", "score")}


def _bar_label(exp: Experiment) -> str:
    return f"pretraining {exp.name}" if exp.pretrain is not None else f"{exp.name} (real days)"


def finish_run(run: ResolvedExperiment, out: Path, ckpt: Path, wall_time_s: float, extra: dict | None = None) -> dict:
    """Copy the tables of a run's final checkpoint into `out` and write its summary.json there
    (a sweep calls it for each trial's folder)."""
    from rllib_office.control.tables import COUNTS_FILE, DAYS_FILE, EVALS_FILE, SIMULATED_DAYS
    from rllib_office.orchestration.scoring import run_summary
    from rllib_office.orchestration.training.controllers import extra_scores
    from rllib_office.planning.model import METADATA_FILE
    from rllib_office.rl.ensemble_mixing import ENSEMBLE_DIR
    from rllib_office.rl.mixing import PLANNING_DIR

    exp = run.experiment
    for name in (DAYS_FILE, EVALS_FILE):
        shutil.copyfile(ckpt / name, out / name)
    counts = json.loads((ckpt / COUNTS_FILE).read_text())
    summary = run_summary(exp, out, counts, wall_time_s=wall_time_s)
    summary.update(extra_scores(exp, exp.office, summary["tou_usd_per_day"]))
    summary.update({"checkpoint": str(ckpt), **(extra or {})})
    if (ckpt / PLANNING_DIR).exists():  # DAgger: its planning model, and how well it predicts
        shutil.copytree(ckpt / PLANNING_DIR, out / PLANNING_DIR, dirs_exist_ok=True)
        meta = json.loads((out / PLANNING_DIR / METADATA_FILE).read_text())
        summary["planning_model"] = {
            "folder": str(out / PLANNING_DIR),
            "data_days": meta["config"]["data_days"],
            "heldout": meta["report"]["heldout"],
            "test": meta["report"]["test"],
        }
    if (ckpt / ENSEMBLE_DIR).exists():  # Reverse DAgger: its online ensemble and its tracked error
        shutil.copytree(ckpt / ENSEMBLE_DIR, out / ENSEMBLE_DIR, dirs_exist_ok=True)
        meta = json.loads((out / ENSEMBLE_DIR / METADATA_FILE).read_text())
        summary["planning_ensemble"] = {"folder": str(out / ENSEMBLE_DIR), **meta}
    if run.init_checkpoint:  # the pretraining's simulated days (up to its checkpoint) are this controller's too
        init = local_checkpoint(run.init_checkpoint)
        pre = json.loads((init / COUNTS_FILE).read_text())[SIMULATED_DAYS]
        summary["simulated_days_pretraining"] = pre
        summary["simulated_days"] += pre
    (out / SUMMARY).write_text(json.dumps(summary, indent=2))
    return summary
