"""Experiment (validated YAML) -> the RLlib AlgorithmConfig of its algorithm on the suite's protocol."""

from __future__ import annotations

from typing import Any

from rllib_office.orchestration.config.experiment import PLANNING_DATA, Experiment
from rllib_office.sim.env import ENV_ID, OfficeEnv


def algorithm_config(exp: Experiment, init_weights: str | None = None, replay_dataset: str | None = None):
    """The AlgorithmConfig of an experiment's `algorithm` (OfficeSACConfig for SAC);
    `init_weights` is a checkpoint to start from (on this machine), `replay_dataset` the one
    balanced replay draws from (`online.offline_fraction` > 0; both as
    rllib_office.orchestration.training.resolve found them)."""
    from rllib_office.data.locate import dataset_location
    from rllib_office.rl.module import network_config
    from rllib_office.rl.offline_algorithms import config_class, training_args
    from rllib_office.rl.offline_input import TransitionOfflineData

    env_config = {"scenario": exp.scenario, **exp.scenario_overrides}
    s = exp.sac
    cfg = (
        config_class(exp.algorithm)()
        .rl_module(model_config=network_config(s.hidden, s.activation))
        .training(
            **training_args(exp.algorithm, s.model_dump()),
            **algorithm_options(exp),
            initial_weights=init_weights,
        )
        .learners(num_learners=0)
        .debugging(seed=exp.seed)
        .reporting(min_time_s_per_iteration=0)
    )
    if exp.pretrain is not None:
        env = OfficeEnv(**env_config)  # the spaces of the data (the env itself is not stepped)
        p = exp.pretrain
        cfg = (
            cfg.environment(observation_space=env.observation_space, action_space=env.action_space)
            .offline_data(input_=[str(dataset_location(p.dataset))], offline_data_class=TransitionOfflineData)
            .training(
                offline_updates_per_iteration=p.updates_per_iteration,
                eval_env_id=ENV_ID,
                eval_env_config=env_config,
            )
            .reporting(min_sample_timesteps_per_iteration=0, min_train_timesteps_per_iteration=0)
            .offline_only()
        )
    if exp.online is not None:
        o = exp.online
        cfg = (
            cfg.environment(ENV_ID, env_config=env_config)
            .env_runners(
                num_env_runners=exp.num_env_runners,
                num_envs_per_env_runner=o.days_per_iteration,
                rollout_fragment_length=1,
            )
            .training(
                updates_per_day=o.updates_per_day,
                learning_starts_days=o.learning_starts_days,
                actor_starts_days=o.actor_starts_days,
                eval_every_days=o.eval_every_days,
                eval_days=o.eval_days,
                explore_every_iterations=o.explore_every_iterations,
                replay_buffer_config={"capacity": o.replay_capacity},  # the type: OfficeSACConfig's
            )
            .reporting(min_sample_timesteps_per_iteration=o.days_per_iteration)
        )
        if o.offline_fraction > 0:
            if replay_dataset is None:
                raise ValueError(
                    f"experiment {exp.name!r}: online.offline_fraction > 0 needs the resolved replay_dataset"
                )
            offline = dataset_location(replay_dataset)  # a URI's dataset: copied to this node
            cfg = cfg.training(offline_replay={"input": [str(offline)], "fraction": o.offline_fraction})
    if exp.planning is not None:
        p = exp.planning
        settings = {
            "model": exp.planning_model_config().model_dump(mode="json"),
            "data": PLANNING_DATA[exp.kind],
            "seed": exp.seed,
            "initial_ratio": p.initial_ratio,
            "decay": p.decay,
        }
        cfg = cfg.training(planning=settings)
    if exp.ensemble is not None:  # Reverse DAgger (rllib_office.rl.ensemble_mixing)
        e = exp.ensemble
        settings = {
            "data": "ensemble",
            "seed": exp.seed,
            "ensemble": exp.ensemble_config().model_dump(mode="json"),
            "max_ratio": e.max_ratio,
            "error_high_usd": e.error_high_usd,
            "error_low_usd": e.error_low_usd,
            "max_disagreement_usd": e.max_disagreement_usd,
            "screen_candidates": e.screen_candidates,
            "screen_kappa": e.screen_kappa,
        }
        cfg = cfg.training(planning=settings)
    return cfg


def algorithm_options(exp: Experiment) -> dict[str, Any]:
    """The experiment's options of its algorithm (its section, or a registered one's
    `algorithm_options`, as validated), under the names RLlib's config takes."""
    from rllib_office.rl.algorithm_registry import check_options, traits

    section = traits(exp.algorithm).section
    if section is not None:
        return getattr(exp, section).model_dump()
    return check_options(exp.algorithm, exp.algorithm_options)
