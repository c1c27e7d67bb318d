"""`rllib-office bench env`: days per second of `env.step`, one process, one core."""

from __future__ import annotations

import time
from dataclasses import dataclass

import gymnasium as gym
import numpy as np

from rllib_office.sim.env import ENV_ID


@dataclass(frozen=True)
class EnvBench:
    scenario: str
    people: int
    days: int
    seconds: float

    @property
    def days_per_s(self) -> float:
        return self.days / self.seconds


def bench_env(scenario: str, days: int = 50_000, seed: int = 0) -> EnvBench:
    """Steps the registered env (with gymnasium's wrappers, as RLlib makes it) on random actions.

    A short warm-up first loads the compiled kernels, so the figure is the steady state.
    """
    env = gym.make(ENV_ID, scenario=scenario)
    actions = np.random.default_rng(seed).uniform(-1, 1, (days, 10)).astype(np.float32)
    env.reset(seed=seed)
    for a in actions[:100]:
        env.step(a)
    start = time.perf_counter()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    seconds = time.perf_counter() - start
    return EnvBench(scenario, env.unwrapped.scenario.people, days, seconds)
