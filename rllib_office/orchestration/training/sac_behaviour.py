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

    # The protocol's fields default to the experiment YAML's own (one home for each default).
    experiment: str = Field(description="experiment YAML in tune_configs/experiments/ (its SAC protocol)")
    updates_per_day: float | None = Field(None, ge=0, description="default: the experiment's")
    learning_starts_days: int | None = Field(None, ge=0, description="default: the experiment's")
    days_per_iteration: int | None = Field(None, ge=1, description="default: the experiment's")


def sac_behaviour(ctx: BehaviourContext) -> np.ndarray:
    """The actions of `ctx.days` real days of a SAC run on the variant, seeded from its stream."""
    from rllib_office.orchestration.config.experiment import load_experiment
    from rllib_office.orchestration.training.algo_config import algorithm_config
    from rllib_office.paths import CONFIG_DIR

    opts = SACBehaviourOptions.model_validate(ctx.options)
    path = CONFIG_DIR / "experiments" / opts.experiment
    given = opts.model_dump(exclude={"experiment"}, exclude_none=True)
    per_iter = given.get("days_per_iteration") or load_experiment(path).online.days_per_iteration
    online = {**given, "real_days": per_iter * -(-ctx.days // per_iter), "eval_every_days": max(ctx.days, 1)}
    exp = load_experiment(path, {"seed": int(ctx.rng.integers(2**31 - 1)), "online": online})
    config = algorithm_config(exp).environment(env_config={"scenario": ctx.env.scenario})
    algo = config.build_algo()
    try:
        while len(algo.day_log) < ctx.days:
            algo.train()
        return algo.local_replay_buffer.in_order()["actions"][: ctx.days].copy()
    finally:
        algo.stop()


register_behaviour("sac", sac_behaviour, SACBehaviourOptions)
