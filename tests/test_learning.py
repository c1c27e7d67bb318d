"""SAC learns: on a tiny office with a known answer, 200 updates take its policy's cost far down.

The office: one worker (the officelearn-2021 baseline and tariff) following the paper's linear
response, d = clip(b - 10 p, floor, ceiling), with the log-cost reward (no d_hat penalty).
More points mean less demand at every hour, so the best signal is all points at the maximum:
$48.18/day, against $91.05 at 5 points everywhere, which is about where an untrained policy's
deterministic action (near a = 0) lands. The replay buffer holds 1,000 days of uniformly
random actions; the suite's SAC (its RLModule, learner and loss) takes 200 minibatch updates
in one `learner_group.update` call, as a training iteration does, and the deterministic policy
is evaluated on the office before and after.

Measured before setting the bar (seeds 0-9, this config; `scripts/learning_bar.py` prints
it): day-0 cost $88.2-95.1, after 100 updates $48.9-58.6, after 200 updates $48.2-48.9.
The bar, below $60 and at least $25 under day 0, leaves a wide margin on both sides: a
learner whose gradients are computed but never applied keeps its day-0 policy.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from ray.rllib.core.columns import Columns

from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.orchestration.training.algo_config import algorithm_config
from rllib_office.rl.replay import learner_batch
from rllib_office.sim.env import OfficeEnv

pytestmark = pytest.mark.slow  # SAC trained until its cost falls

EXPERIMENTS = Path(__file__).resolve().parents[1] / "tune_configs" / "experiments"
TINY_OFFICE = {"response": "linear", "reward": "log_cost", "people": 1}
UPDATES, BATCH, DATA_DAYS = 200, 64, 1000


def learning_curve(seed: int, at: tuple[int, ...] = (UPDATES,)) -> tuple[float, list[float]]:
    """The deterministic policy's $/day before training and after each count of updates in `at`
    (one `learner_group.update` call per step between counts). Ray must be initialized."""
    lr = 3e-3  # faster than the protocol's 3e-4: a few hundred updates must suffice
    exp = load_experiment(
        EXPERIMENTS / "online_sac_smoke.yaml",
        {
            "seed": seed,
            "scenario_overrides": TINY_OFFICE,
            "sac": {"hidden": [32, 32], "batch_size": BATCH, "initial_alpha": 0.01, "actor_lr": lr,
                    "critic_lr": lr, "alpha_lr": lr},
        },
    )  # fmt: skip
    env = OfficeEnv(exp.scenario, **exp.scenario_overrides)
    obs, _ = env.reset(seed=seed)
    actions = np.random.default_rng(seed).uniform(-1, 1, (DATA_DAYS, 10)).astype(np.float32)
    days = env.office.evaluate(env.office.points_from_action(actions))
    algo = algorithm_config(exp).build_algo()
    try:
        algo.local_replay_buffer.add(
            {
                Columns.OBS: np.tile(obs, (DATA_DAYS, 1)),
                Columns.ACTIONS: actions,
                Columns.REWARDS: days.reward.astype(np.float32),
                Columns.NEXT_OBS: np.tile(obs, (DATA_DAYS, 1)),
                Columns.TERMINATEDS: np.ones(DATA_DAYS, np.bool_),  # one-day episodes
            }
        )
        day_0 = algo.books.evaluate(algo.policy, algo.iteration)["cost_usd"]
        costs, done = [], 0
        for n in at:
            batch = learner_batch(algo.local_replay_buffer.sample((n - done) * BATCH))
            algo.learner_group.update(batch=batch, minibatch_size=BATCH, num_epochs=1, shuffle_batch_per_epoch=False)
            costs.append(algo.books.evaluate(algo.policy, algo.iteration)["cost_usd"])
            done = n
    finally:
        algo.stop()
    return day_0, costs


def test_the_tiny_offices_best_signal_is_every_point_at_its_maximum():
    env = OfficeEnv("officelearn-2021", **TINY_OFFICE)
    best = env.office.evaluate(np.full(10, env.scenario.points_max)).cost_usd[0]
    assert best == pytest.approx(48.179, abs=1e-3)
    assert env.office.evaluate(np.full(10, env.scenario.points_max / 2)).cost_usd[0] == pytest.approx(91.054, abs=1e-3)


@pytest.mark.parametrize("seed", [0])
def test_sac_policy_cost_falls_far_below_its_day_0_cost(ray_session, seed):
    day_0, (trained,) = learning_curve(seed)
    assert day_0 > 80, f"an untrained policy should be near $91/day (got {day_0:.2f})"
    assert trained < 60 and trained < day_0 - 25, f"day 0 ${day_0:.2f}/day, after {UPDATES} updates ${trained:.2f}"
