"""`rllib-office bench learner`: the suite's RLlib SAC updates/s against a plain-torch SAC update.

All in one process, on the same networks (the experiment's `sac` block) and batch size:
- online: `OfficeSAC.train()` on the target office, one update per real day, everything
  included (env runner sampling, replay add and sample, learner, weight sync, evaluation);
- offline: `OfficeSAC.train()` on a dataset (sampling the in-memory offline input included);
- torch: `TorchSAC.update` on ready-made tensors (the ceiling: nothing but the arithmetic).

The three are interleaved: `rounds` rounds, each timing online, offline and torch for
`seconds / rounds` apiece, so a machine that others share slows all three alike; each rate is
its updates over its time summed over the rounds. All three run at the torch threads of a Tune
trial by default (where the suite's learner runs; `bench protocol` compares at the same count):
at more threads the reference's matrix products speed up and the framework's work does not.
"""

from __future__ import annotations

import tempfile
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from rllib_office.orchestration.config.experiment import Experiment, load_experiment
from rllib_office.paths import CONFIG_DIR


@dataclass(frozen=True)
class LearnerBench:
    rllib_updates_per_s: float
    rllib_offline_updates_per_s: float
    torch_updates_per_s: float
    batch_size: int
    torch_threads: int

    @property
    def ratio(self) -> float:
        return self.rllib_updates_per_s / self.torch_updates_per_s

    @property
    def offline_ratio(self) -> float:
        return self.rllib_offline_updates_per_s / self.torch_updates_per_s

    def as_dict(self) -> dict[str, float]:
        return {**asdict(self), "ratio": self.ratio, "offline_ratio": self.offline_ratio}


class Rate:
    """Updates and seconds of one timed loop, summed over the rounds it runs."""

    def __init__(self, step, count) -> None:
        self.step, self.count = step, count  # one unit of work; updates done so far
        self.updates, self.seconds = 0.0, 0.0

    def run(self, seconds: float) -> None:
        start, n0 = time.perf_counter(), self.count()
        while time.perf_counter() - start < seconds:
            self.step()
        self.seconds += time.perf_counter() - start
        self.updates += self.count() - n0

    @property
    def per_s(self) -> float:
        return self.updates / self.seconds


def _torch_rate(exp: Experiment, obs_dim: int, act_dim: int) -> Rate:
    import torch

    from rllib_office.rl.torch_reference import TorchSAC

    s = exp.sac
    sac = TorchSAC(obs_dim, act_dim, list(s.hidden), s.activation, s.actor_lr, s.gamma, s.tau)
    rng = np.random.default_rng(0)
    n = s.batch_size
    batches = [
        {
            "obs": torch.as_tensor(rng.random((n, obs_dim), np.float32)),
            "actions": torch.as_tensor(rng.uniform(-1, 1, (n, act_dim)).astype(np.float32)),
            "rewards": torch.as_tensor(rng.normal(-5, 0.3, n).astype(np.float32)),
            "new_obs": torch.as_tensor(rng.random((n, obs_dim), np.float32)),
            "terminateds": torch.ones(n),
        }
        for _ in range(8)
    ]
    for b in batches:
        sac.update(b)
    done = [0]

    def step() -> None:
        sac.update(batches[done[0] % len(batches)])
        done[0] += 1

    return Rate(step, lambda: done[0])


def online_algo() -> tuple[Experiment, Any, Callable[[], float]]:
    """online_sac's experiment and algorithm, trained until its replay holds the days learning
    starts at (so every later iteration updates), and a count of its updates so far."""
    from rllib_office.orchestration.training.algo_config import algorithm_config

    exp = load_experiment(CONFIG_DIR / "experiments" / "online_sac.yaml")
    algo = algorithm_config(exp).build_algo()
    try:
        while len(algo.local_replay_buffer) < exp.online.learning_starts_days:
            algo.train()
    except BaseException:
        algo.stop()
        raise
    return exp, algo, lambda: len(algo.day_log) * exp.online.updates_per_day


def offline_algo(dataset: str) -> tuple[Experiment, Any, Callable[[], float]]:
    """pretrain_sac's experiment and algorithm on `dataset`, and a count of its updates so far."""
    from rllib_office.orchestration.training.algo_config import algorithm_config

    exp = load_experiment(CONFIG_DIR / "experiments" / "pretrain_sac.yaml", {"pretrain": {"dataset": dataset}})
    algo = algorithm_config(exp).build_algo()
    return exp, algo, lambda: algo.iteration * exp.pretrain.updates_per_iteration


def bench_learner(
    seconds: float = 20.0, dataset: str | None = None, rounds: int = 4, threads: int | None = None
) -> LearnerBench:
    """Measure the three rates, interleaved; `dataset` is a dataset folder (default: a fresh smoke
    one). All three run at `threads` torch threads; by default a Tune trial's (Ray's one-CPU
    worker: 1), where the suite's learner runs, as `bench protocol` measures."""
    from rllib_office.orchestration.bench.protocol import torch_threads, torch_threads_of_a_trial
    from rllib_office.ray_setup import init_ray

    init_ray()
    with torch_threads(threads or torch_threads_of_a_trial()):
        return _bench(seconds, dataset, rounds)


def _bench(seconds: float, dataset: str | None, rounds: int) -> LearnerBench:
    import torch

    from rllib_office.data.generate import generate_dataset

    algos = []
    with tempfile.TemporaryDirectory() as tmp:
        try:
            online, algo, updates = online_algo()
            algos.append(algo)
            rates = [Rate(algo.train, updates)]
            data = dataset or str(generate_dataset("smoke", Path(tmp) / "smoke", progress=False))
            _, off, off_updates = offline_algo(data)
            algos.append(off)
            rates.append(Rate(off.train, off_updates))
            rates.append(_torch_rate(online, 10, 10))
            for rate in rates:  # warm-up: the first calls of each
                for _ in range(3):
                    rate.step()
            for _ in range(rounds):
                for rate in rates:
                    rate.run(seconds / rounds)
        finally:
            for algo in algos:
                algo.stop()
    online_rate, offline_rate, torch_rate = (r.per_s for r in rates)
    return LearnerBench(online_rate, offline_rate, torch_rate, online.sac.batch_size, torch.get_num_threads())
