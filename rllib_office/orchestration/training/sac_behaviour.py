"""The `sac` behaviour of the dataset generator: the actions of a SAC run training in a variant.

As the original work recorded its pretraining data, each environment variant gets its own SAC
run (the suite's OfficeSAC, the experiment `options.experiment` with the variant as its office),
and the dataset keeps the actions that run deployed, in the order it took them, exploration
included. The generator then passes them through the simulator for the rewards, as it does for
every behaviour. Runs inside the generator's Ray task (one local learner, no env-runner actors).
"""

from __future__ import annotations

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from rllib_office.data.behaviour import BehaviourContext, register_behaviour


class SACBehaviourOptions(BaseModel):
    """`behaviour: {name: sac, options: {...}}` in a dataset config."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    experiment: str = Field("online_sac.yaml", description="experiment YAML in tune_configs/experiments/")
    updates_per_day: float = Field(1.0, ge=0)
    learning_starts_days: int = Field(100, ge=0)
    days_per_iteration: int = Field(10, ge=1)


def sac_behaviour(ctx: BehaviourContext) -> np.ndarray:
    """The actions of `ctx.days` real days of a SAC run on the variant, seeded from its stream."""
    from rllib_office.orchestration.config.experiment import load_experiment
    from rllib_office.orchestration.training.algo_config import algorithm_config
    from rllib_office.paths import CONFIG_DIR

    opts = SACBehaviourOptions.model_validate(ctx.options)
    per_iter = opts.days_per_iteration
    exp = load_experiment(
        CONFIG_DIR / "experiments" / opts.experiment,
        {
            "seed": int(ctx.rng.integers(2**31 - 1)),
            "online": {
                "real_days": per_iter * -(-ctx.days // per_iter),
                "days_per_iteration": per_iter,
                "updates_per_day": opts.updates_per_day,
                "learning_starts_days": opts.learning_starts_days,
                "eval_every_days": max(ctx.days, 1),
            },
        },
    )
    config = algorithm_config(exp).environment(env_config={"scenario": ctx.env.scenario})
    algo = config.build_algo()
    try:
        while len(algo.day_log) < ctx.days:
            algo.train()
        return algo.local_replay_buffer.in_order()["actions"][: ctx.days].copy()
    finally:
        algo.stop()


register_behaviour("sac", sac_behaviour, SACBehaviourOptions)
