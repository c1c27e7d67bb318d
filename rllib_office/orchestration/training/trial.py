"""The suite's one Tune Trainable: a trial that holds an experiment's controller (an RLlib
Algorithm, or a black-box controller) and trains it one iteration per step until its schedule ends.

`rllib-office train` runs one `TrainTrial` (the validated experiment and what it reads, resolved
before Ray started, passed with `tune.with_parameters`); a sweep runs many `SweepTrial`s, whose
Tune param space is small (the experiment's name, the grid's values) so trial folders and `tune
ls` stay readable, each building its Experiment from that and the sweep's constant part
(`SweepConstants`, which holds what the driver resolved). No trial looks a run folder up. Both stop,
checkpoint and report the same way, so a `train` run and a sweep's trial have the same files.
Holding the controller, rather than being it, lets one Tune experiment mix algorithms (SAC, the
DAgger variants, Optuna samplers) and stop each trial by its own schedule. Checkpoints are the
controller's own, so they carry the day and evaluation tables.
"""

from __future__ import annotations

from typing import Any

from pydantic import BaseModel, ConfigDict
from ray import tune
from ray.train._internal.checkpoint_manager import _TrainingResult

from rllib_office.control.controller import Controller
from rllib_office.orchestration.config.experiment import Experiment
from rllib_office.orchestration.config.sweep import PRETRAIN_CHECKPOINT, ResolvedSweep
from rllib_office.orchestration.training.faults import check_stored, not_restored, restore_metrics, written_files
from rllib_office.orchestration.training.resolve import ResolvedExperiment, RunInputs

NODE_ID, NODE_IP = "node_id", "node_ip"


class SweepConstants(BaseModel):
    """What every trial of a sweep shares: the validated sweep, the pretrain checkpoints and
    what the trials read, as the driver resolved it."""

    model_config = ConfigDict(frozen=True)

    resolved: ResolvedSweep
    checkpoints: dict[str, str] = {}  # checkpoint folder name -> its path
    final_checkpoint: str | None = None  # the name fine-tuned when the grid has no checkpoint dimension
    inputs: RunInputs = RunInputs()  # (a sweep.json written before the driver resolved them has none)

    def trial_experiment(self, config: dict[str, Any]) -> Experiment:
        """The Experiment a trial with Tune config `config` runs (the driver calls it too)."""
        name = config.get(PRETRAIN_CHECKPOINT) or self.final_checkpoint
        return self.resolved.trial_experiment(config, self.checkpoints[name] if name else None)

    def trial_run(self, config: dict[str, Any]) -> ResolvedExperiment:
        """That Experiment with what it reads."""
        return self.inputs.of(self.trial_experiment(config))


def trial_resources(exp: Experiment, cpu: float = 1.0, gpu: float = 0.0) -> tune.PlacementGroupFactory:
    """A trial's bundles: `cpu`/`gpu` for the controller, one CPU more per remote env runner."""
    return tune.PlacementGroupFactory([{"CPU": cpu, "GPU": gpu}] + [{"CPU": 1.0}] * exp.num_env_runners)


class ExperimentTrial(tune.Trainable):
    """Trains one experiment's controller, one iteration per step, until its schedule ends."""

    def start(self, run: ResolvedExperiment) -> None:
        import ray

        from rllib_office.orchestration.training.controllers import build_controller
        from rllib_office.orchestration.training.schedule import schedule
        from rllib_office.ray_setup import quiet_ray

        quiet_ray()
        self.algo: Controller = build_controller(run)  # whatever its kind: the trial knows only the seam
        self.schedule = schedule(run)
        node_id = ray.get_runtime_context().get_node_id()  # the node's address as the cluster knows it
        ip = next((n["NodeManagerAddress"] for n in ray.nodes() if n["NodeID"] == node_id), None)
        self.node = {NODE_ID: node_id, NODE_IP: ip}
        self.restored = not_restored()

    def step(self) -> dict[str, Any]:
        result = self.algo.train()
        s = self.schedule
        reached = (self.iteration + 1 if s.key == "training_iteration" else result.get(s.key, 0)) >= s.stop_at
        every = s.checkpoint_every
        return {
            **result,
            **self.node,
            **self.restored,
            "done": bool(reached),
            "should_checkpoint": (self.iteration + 1) % every == 0,
        }

    def restore(self, checkpoint_path: Any) -> None:
        """Tune's restore (a failed trial restarted, or a resumed run), remembered: the results
        after it name the checkpoint, its iteration and the node that wrote it (faults.py)."""
        super().restore(checkpoint_path)
        if isinstance(checkpoint_path, _TrainingResult):
            ckpt, metrics = checkpoint_path.checkpoint.path, checkpoint_path.metrics or {}
        else:  # a path or a Checkpoint: no result to read the node from
            ckpt, metrics = getattr(checkpoint_path, "path", str(checkpoint_path)), {}
        self.restored = restore_metrics(ckpt, {"training_iteration": self.iteration, **metrics}, NODE_ID)

    def save_checkpoint(self, checkpoint_dir: str) -> None:
        self.algo.save_checkpoint(checkpoint_dir)
        self.written = written_files(checkpoint_dir)

    def save(self, checkpoint_dir: str | None = None) -> _TrainingResult:
        """Tune's save, then a check that every file of the checkpoint reached the storage.
        pyarrow can drop a failed S3 upload of a file ("Error ignored when destroying file")
        and report the copy done, so Tune would register a checkpoint with a file missing; an
        error here fails the trial instead, and Tune restarts it from its previous checkpoint."""
        result = super().save(checkpoint_dir)
        check_stored(result.checkpoint.filesystem, result.checkpoint.path, getattr(self, "written", {}))
        return result

    def load_checkpoint(self, checkpoint_dir: str) -> None:
        self.algo.load_checkpoint(checkpoint_dir)

    def cleanup(self) -> None:
        """Stop the controller and collect it now: RLlib's LearnerGroup.__del__ otherwise may run
        while Tune's SIGTERM ends the actor, and print an 'Exception ignored' traceback (seen once
        in 18 trials of a quickstart probe) although the trial finished."""
        import gc

        self.algo.stop()
        del self.algo
        gc.collect()


class TrainTrial(ExperimentTrial):
    """`rllib-office train`: the one trial of a run folder (`run`: the ResolvedExperiment as JSON)."""

    def setup(self, config: dict[str, Any], run: dict[str, Any]) -> None:
        self.start(ResolvedExperiment.model_validate(run))


class SweepTrial(ExperimentTrial):
    """A sweep's trial: its Experiment from Tune's config and the sweep's constants."""

    def setup(self, config: dict[str, Any], constants: dict[str, Any]) -> None:
        self.start(SweepConstants.model_validate(constants).trial_run(config))
