"""The suite's protocol on any RLlib Algorithm: the day batches, the blending input, the books.

`ProtocolConfig` and `OfficeProtocol` are mixins put before an RLlib AlgorithmConfig and
Algorithm in the bases (`OfficeSAC(OfficeProtocol, SAC)`, `OfficeCQL(OfficeProtocol, CQL)`,
...): RLlib's own classes, learners and modules, with the suite's training step and books.

Online, each training iteration deploys `rollout_fragment_length` real days through the env
runners, stores them as transitions, logs each as a row, and takes `updates_per_day` gradient
steps per day in ONE `learner_group.update` call (minibatches of `train_batch_size_per_learner`).
Offline (an `input_` dataset), it samples `self.offline_data`, as RLlib's CQL does, for
`offline_updates_per_iteration` steps. `initial_weights` moves a pretrained RLModule in
(rllib_office.rl.initial_weights). With `planning` set (DAgger SAC, Reverse DAgger SAC), each
online iteration also adds the planning days of its mixer (rllib_office.rl.mixer.Mixer) to the
same replay buffer and learns from both at once.

The algorithm is then training_step and what RLlib asks of a subclass, as RLlib's own algorithms
are; the rest is parts it holds, each behind one interface: who deploys the real days
(rllib_office.rl.deployment, rllib_office.rl.screened_days), the books (rllib_office.rl.books:
tables, counts, result keys, evaluations), the mixer, the blending input and the learner's
policy as the driver acts with it (rllib_office.rl.policy). Whatever the learner, it receives
the same numpy minibatches (rllib_office.rl.replay.learner_batch), never RLlib's learner
connector pipeline.
"""

from __future__ import annotations

import math
import shutil
import tempfile
from pathlib import Path
from typing import Any

import numpy as np
import torch
from ray.rllib.algorithms.algorithm import Algorithm
from ray.rllib.algorithms.algorithm_config import AlgorithmConfig, NotProvided
from ray.rllib.utils.annotations import override
from ray.rllib.utils.checkpoints import Checkpointable
from ray.rllib.utils.metrics import (
    ENV_RUNNER_SAMPLING_TIMER,
    LEARNER_RESULTS,
    LEARNER_UPDATE_TIMER,
    NUM_ENV_STEPS_SAMPLED_LIFETIME,
    OFFLINE_SAMPLING_TIMER,
    REPLAY_BUFFER_ADD_DATA_TIMER,
    REPLAY_BUFFER_SAMPLE_TIMER,
    SYNCH_WORKER_WEIGHTS_TIMER,
    TIMERS,
)

from rllib_office.control.tables import DEPLOYED_COST, RowLog
from rllib_office.rl.blending_input import BlendingInput
from rllib_office.rl.books import Books
from rllib_office.rl.deployment import Deployment, EnvRunnerDeployment
from rllib_office.rl.ensemble_mixing import ENSEMBLE_DATA, EnsembleMixer
from rllib_office.rl.initial_weights import load_module_weights
from rllib_office.rl.mixer import Mixer
from rllib_office.rl.mixing import DATA_SOURCES, PlanningMixer
from rllib_office.rl.offline_input import transition_buffer
from rllib_office.rl.policy import LearnerPolicy
from rllib_office.rl.registration import register as register_envs
from rllib_office.rl.replay import EPISODE_BUFFER_TYPE, TransitionReplayBuffer, learner_batch
from rllib_office.rl.screened_days import ScreenedDays, ScreenedDeployment

PLANNING_SAMPLING_TIMER = "planning_sampling"  # the timer of the mixer's planning days
OFFICE = "office"  # key of the suite's own state inside the algorithm's checkpointed state
ALGO_LOGDIR_PREFIX = "rllib-office-algo-"  # the temporary logdir of an algorithm built outside Tune


class ProtocolConfig:
    """The suite's schedule on an RLlib AlgorithmConfig (a mixin before it in the bases):
    updates per real day, evaluation, initial weights, the transition buffer, the mixer."""

    def __init__(self, algo_class: type | None = None) -> None:
        super().__init__(algo_class=algo_class)
        # RLlib's offline algorithms (MARWIL, BC, IQL) start offline-only; the protocol deploys
        # real days unless `offline_only()` says otherwise, and its batch path feeds the one
        # local learner one sample per iteration (RLlib's check for num_learners=0 asks for this).
        self._is_online = True
        self.dataset_num_iters_per_learner = 1
        # The suite's envs into Tune's registry (its env runners look them up there), before an
        # Algorithm resolves `env`: every OfficeSAC, in a Tune trial too, starts from this config.
        register_envs()
        self.updates_per_day = 1.0
        self.learning_starts_days = 256
        self.actor_starts_days = 0  # critic warm-up: the actor steps from this many real days on
        self.offline_updates_per_iteration = 100
        self.eval_every_days = 50
        self.eval_days = 1
        # Paid-for exploration: the stochastic policy is deployed on every k-th iteration (and
        # until learning starts), the deterministic one otherwise; 1 is RLlib's SAC.
        self.explore_every_iterations = 1
        self.initial_weights: str | None = None
        # Also take SAC's temperature from `initial_weights` (the old RLlib stack, which the paper
        # used, kept log_alpha in the model, so restoring weights restored it).
        self.initial_alpha_from_weights = True
        self.adam_betas = (0.9, 0.999)
        # The env on which the deterministic policy is evaluated (default: the training env).
        self.eval_env_id: str | None = None
        self.eval_env_config: dict[str, Any] = {}
        # DAgger blending (rllib_office.rl.mixing.PlanningMixer's settings, or with data "ensemble"
        # Reverse DAgger's, rllib_office.rl.ensemble_mixing.EnsembleMixer); None: plain SAC.
        self.planning: dict[str, Any] | None = None
        # Balanced replay ({"input": [dataset folders], "fraction": f}): f of each online update's
        # batch is drawn from these offline transitions, the rest from the real days; None: real only.
        self.offline_replay: dict[str, Any] | None = None
        # The replay buffer the real days go into (a TransitionReplayBuffer or a subclass; of
        # `replay_buffer_config` only the capacity is read: RLlib's SAC insists its `type` name an
        # episode buffer, which the suite's batch path does not use).
        self.transition_buffer_class: type[TransitionReplayBuffer] = TransitionReplayBuffer
        self.replay_buffer_config = {"type": EPISODE_BUFFER_TYPE, "capacity": 1_000_000}

    @override(AlgorithmConfig)
    def training(
        self,
        *,
        updates_per_day: float = NotProvided,
        learning_starts_days: int = NotProvided,
        actor_starts_days: int = NotProvided,
        offline_updates_per_iteration: int = NotProvided,
        eval_every_days: int = NotProvided,
        eval_days: int = NotProvided,
        explore_every_iterations: int = NotProvided,
        initial_weights: str | None = NotProvided,
        initial_alpha_from_weights: bool = NotProvided,
        adam_betas: tuple[float, float] = NotProvided,
        eval_env_id: str = NotProvided,
        eval_env_config: dict[str, Any] = NotProvided,
        planning: dict[str, Any] | None = NotProvided,
        offline_replay: dict[str, Any] | None = NotProvided,
        transition_buffer_class: type[TransitionReplayBuffer] = NotProvided,
        replay_buffer_config: dict[str, Any] = NotProvided,
        **kwargs: Any,
    ) -> ProtocolConfig:
        super().training(**kwargs)
        # Taken here for every algorithm, not passed on: RLlib's IQL, MARWIL and BC take no
        # replay_buffer_config, yet online their real days go into the suite's buffer of this capacity.
        if replay_buffer_config is not NotProvided:
            self.replay_buffer_config = {**self.replay_buffer_config, **replay_buffer_config}
        given = {
            "updates_per_day": updates_per_day,
            "learning_starts_days": learning_starts_days,
            "actor_starts_days": actor_starts_days,
            "offline_updates_per_iteration": offline_updates_per_iteration,
            "eval_every_days": eval_every_days,
            "eval_days": eval_days,
            "explore_every_iterations": explore_every_iterations,
            "initial_weights": initial_weights,
            "initial_alpha_from_weights": initial_alpha_from_weights,
            "adam_betas": adam_betas,
            "eval_env_id": eval_env_id,
            "eval_env_config": eval_env_config,
            "planning": planning,
            "offline_replay": offline_replay,
            "transition_buffer_class": transition_buffer_class,
        }
        for key, value in given.items():
            if value is not NotProvided:
                setattr(self, key, value)
        return self

    def offline_only(self) -> ProtocolConfig:
        """Train from `input_` alone: no env runners (as RLlib's MARWIL config does)."""
        self._is_online = False
        return self

    @override(AlgorithmConfig)
    def validate(self) -> None:
        super().validate()
        if self.num_learners != 0:  # the batch path hands numpy columns to one local learner
            self._value_error(
                f"num_learners must be 0: one local learner takes the suite's batches (got {self.num_learners})"
            )
        if self.updates_per_day < 0:
            self._value_error(f"updates_per_day must be >= 0 (got {self.updates_per_day})")
        if self.actor_starts_days < 0:
            self._value_error(f"actor_starts_days must be >= 0 (got {self.actor_starts_days})")
        if self.offline_updates_per_iteration < 1:
            self._value_error("offline_updates_per_iteration must be >= 1")
        if self.eval_every_days < 1 or self.eval_days < 1:
            self._value_error("eval_every_days and eval_days must be >= 1")
        if self.explore_every_iterations < 1:
            self._value_error(f"explore_every_iterations must be >= 1 (got {self.explore_every_iterations})")
        if self.offline_replay is not None and not 0 <= self.offline_replay.get("fraction", -1) < 1:
            got = self.offline_replay.get("fraction")
            self._value_error(f"offline_replay['fraction'] must be in [0, 1) (got {got!r})")
        buffer = self.transition_buffer_class
        if not (isinstance(buffer, type) and issubclass(buffer, TransitionReplayBuffer)):
            self._value_error(f"transition_buffer_class must be a TransitionReplayBuffer class (got {buffer!r})")
        sources = (*DATA_SOURCES, ENSEMBLE_DATA)
        if self.planning is not None and self.planning.get("data") not in sources:
            self._value_error(f"planning['data'] must be one of {sources} (got {self.planning.get('data')!r})")


class OfficeProtocol:
    """The suite's protocol on an RLlib Algorithm (a mixin before it in the bases): its training
    step takes the suite's batch path (see the module docstring). What it
    holds beside RLlib's parts, each behind one interface: the mixer (rl/mixer.py, or None), the
    deployment of the real days (rl/deployment.py), the books (rl/books.py), the learner's
    policy as the driver acts with it (rl/policy.py) and the blending input (rl/blending_input.py)."""

    @override(Algorithm)
    def _setup_logdir(self) -> None:
        """Ray's Trainable gives an Algorithm built outside Tune (every trial builds its algorithm
        inside its own trainable) an empty folder in ~/ray_results; the suite writes its own
        tables, so that folder is a temporary one here, removed when the algorithm stops."""
        if self._storage:
            super()._setup_logdir()
            return
        self._logdir = tempfile.mkdtemp(prefix=ALGO_LOGDIR_PREFIX)

    @override(Algorithm)
    def cleanup(self) -> None:
        super().cleanup()
        if self._logdir and Path(self._logdir).name.startswith(ALGO_LOGDIR_PREFIX):
            shutil.rmtree(self._logdir, ignore_errors=True)

    @override(Algorithm)
    def setup(self, config: AlgorithmConfig) -> None:
        super().setup(config)
        cfg = self.config
        self.mixer: Mixer | None = _mixer(cfg.planning) if cfg.planning else None
        self.books = Books(cfg, self.mixer, self.metrics)
        self.policy = LearnerPolicy(self.learner_group)
        self.deployment: Deployment = EnvRunnerDeployment(self.env_runner_group, self.metrics, cfg.sample_timeout_s)
        if self.mixer is not None and self.mixer.screen_rule is not None:  # Reverse DAgger's screening
            n_days = cfg.num_envs_per_env_runner * max(1, cfg.num_env_runners)
            screened = ScreenedDays(cfg.env, cfg.env_config, cfg.seed)  # on the driver's own copy of the office
            self.deployment = ScreenedDeployment(self.deployment, screened, self.mixer, n_days)
        self._update_credit = 0.0
        # Online, every minibatch comes through the blending input (real, planning, offline rows).
        self.input: BlendingInput | None = None
        if self.local_replay_buffer is not None:
            fraction = cfg.offline_replay["fraction"] if cfg.offline_replay else 0.0
            offline = None  # balanced replay's offline transitions, read once (`offline_replay`)
            if fraction:  # with their own sampler stream, so blending leaves the real-day draws unchanged
                offline = transition_buffer(cfg.offline_replay["input"], seed=(cfg.seed or 0) + 1)
            self.input = BlendingInput(self.local_replay_buffer, self.mixer, offline, fraction)
        if cfg.initial_weights:
            load_module_weights(self, cfg.initial_weights, with_alpha=cfg.initial_alpha_from_weights)

    @override(Algorithm)
    def _create_local_replay_buffer_if_necessary(self, config: Any) -> TransitionReplayBuffer | None:
        """The configured transition buffer in place of RLlib's own buffers (online only)."""
        if self.config.is_offline:
            return None
        capacity = int(self.config.replay_buffer_config.get("capacity", 1_000_000))
        return self.config.transition_buffer_class(capacity, seed=self.config.seed or 0)

    @override(Algorithm)
    def restore_from_path(self, path: str | Path, *args: Any, **kwargs: Any) -> None:
        """RLlib 2.60's Algorithm.restore_from_path syncs the restored weights to the env runners,
        which an offline algorithm (pretraining) does not have: there, restore the components
        alone, so a killed pretraining resumes from its checkpoint."""
        if self.env_runner_group is None:
            Checkpointable.restore_from_path(self, path, *args, **kwargs)
        else:
            super().restore_from_path(path, *args, **kwargs)

    # -- the Controller seam (rllib_office.control): every controller's two tables ---------------
    @property
    def day_log(self) -> RowLog:
        return self.books.day_log

    @property
    def eval_log(self) -> RowLog:
        return self.books.eval_log

    # -- training ----------------------------------------------------------------------------
    @override(Algorithm)
    def training_step(self) -> None:
        if self.config.is_offline:
            return self._offline_step()
        return self._online_step()

    def _online_step(self) -> None:
        cfg, books = self.config, self.books
        if self.mixer is not None:  # the planning model's data days and its fit, when due
            for row in self.mixer.before_iteration(books.real_days, self.iteration, books.target_env()):
                books.day_log.append(**row)
        # Paid-for exploration: the stochastic policy every `explore_every_iterations`-th iteration,
        # and always before learning starts, counted as the learning gate counts it (the days SAC
        # itself deployed: DAgger's TOU-billed data days are not SAC's exploration).
        explore = books.deployed_days < cfg.learning_starts_days or self.iteration % cfg.explore_every_iterations == 0
        with self.metrics.log_time((TIMERS, ENV_RUNNER_SAMPLING_TIMER)):
            days = self.deployment.deploy(explore, self.policy, books.day_log, self.iteration)
        with self.metrics.log_time((TIMERS, REPLAY_BUFFER_ADD_DATA_TIMER)):
            self.input.add_real(days)
        new_days = len(days)
        if new_days:
            self.metrics.log_value(DEPLOYED_COST, float(np.mean(days.costs)), window=1)
        planning_days = 0
        if self.mixer is not None:  # the mixer's planning days for this iteration's real days
            with self.metrics.log_time((TIMERS, PLANNING_SAMPLING_TIMER)):
                planning_days = self.input.add_planning(self.policy.module, new_days)
            books.simulated_days += planning_days
        if books.deployed_days >= cfg.learning_starts_days:
            self._update_credit += cfg.updates_per_day * (new_days + planning_days)
            n_updates = int(math.floor(self._update_credit + 1e-9))
            self._update_credit -= n_updates
            if n_updates:
                batch_size = cfg.train_batch_size_per_learner
                with self.metrics.log_time((TIMERS, REPLAY_BUFFER_SAMPLE_TIMER)):
                    batch = learner_batch(self.input.sample(n_updates, batch_size))
                self._learn(batch, batch_size)
                with self.metrics.log_time((TIMERS, SYNCH_WORKER_WEIGHTS_TIMER)):
                    self.deployment.sync_weights(self.learner_group)
        books.evaluate_if_due(self.policy, new_days, self.iteration)
        books.log_counts()

    def _offline_step(self) -> None:
        batch_size = self.config.train_batch_size_per_learner
        n = self.config.offline_updates_per_iteration * batch_size
        with self.metrics.log_time((TIMERS, OFFLINE_SAMPLING_TIMER)):
            batch = self.offline_data.sample(num_samples=n)
        self._learn(batch, batch_size)
        self.books.simulated_days += n
        if self.config.eval_env_id:
            self.books.evaluate(self.policy, self.iteration)
        self.books.log_counts()

    def _learn(self, batch: Any, batch_size: int) -> None:
        with self.metrics.log_time((TIMERS, LEARNER_UPDATE_TIMER)):
            results = self.learner_group.update(
                batch=batch,
                minibatch_size=batch_size,
                num_epochs=1,
                shuffle_batch_per_epoch=False,
                timesteps={NUM_ENV_STEPS_SAMPLED_LIFETIME: self.books.real_days},
            )
        self.metrics.aggregate(results, key=LEARNER_RESULTS)

    # -- state -------------------------------------------------------------------------------
    @override(Algorithm)
    def save_checkpoint(self, checkpoint_dir: str) -> None:
        """RLlib's checkpoint, plus the books' tables as they stand at this point."""
        super().save_checkpoint(checkpoint_dir)
        self.books.write(checkpoint_dir, self.iteration)

    @override(Algorithm)
    def get_state(self, *args: Any, **kwargs: Any) -> dict[str, Any]:
        state = super().get_state(*args, **kwargs)
        state[OFFICE] = {
            **self.books.get_state(),
            "update_credit": self._update_credit,
            **(self.input.get_state() if self.input else {"replay": None, "mixer": None}),
            # The driver's env runner's envs, and a screening run's office (rl/deployment.py).
            **self.deployment.get_state(),
            # The random streams RLlib leaves out of its checkpoint, so a resumed run draws what an
            # uninterrupted one would: torch's (SAC's action samples in the loss and, with the
            # driver's own env runner, the exploration) and the offline input's sampler.
            "torch_rng": torch.get_rng_state(),
            "offline_sampler": self.offline_data.buffer.rng_state() if self.config.is_offline else None,
        }
        return state

    @override(Algorithm)
    def set_state(self, state: dict[str, Any]) -> None:
        office = state.pop(OFFICE, None)
        super().set_state(state)
        if office is None:
            return
        self.books.set_state(office)
        self._update_credit = float(office["update_credit"])
        if self.input is not None:
            self.input.set_state(office)
        # Checkpoints from before the streams were kept restore without them (as they did).
        if office.get("torch_rng") is not None:
            torch.set_rng_state(office["torch_rng"])
        if office.get("offline_sampler") is not None and self.config.is_offline:
            self.offline_data.buffer.set_rng_state(office["offline_sampler"])
        self.deployment.set_state(office)


def _mixer(settings: dict[str, Any]) -> Mixer:
    """DAgger's mixer, or Reverse DAgger's when the planning data is the online ensemble."""
    return EnsembleMixer(settings) if settings["data"] == ENSEMBLE_DATA else PlanningMixer(settings)
