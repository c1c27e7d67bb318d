"""`rllib-office bench learner`: the suite's RLlib SAC updates/s against a plain-torch SAC update.

All in one process, on the same networks (the experiment's `sac` block) and batch size:
- online: `OfficeSAC.train()` on the target office, one update per real day, everything
  included (env runner sampling, replay add and sample, learner, weight sync, evaluation);
- offline: `OfficeSAC.train()` on a dataset (sampling the in-memory offline input included);
- torch: `TorchSAC.update` on ready-made tensors (the ceiling: nothing but the arithmetic).

The three are interleaved: `rounds` rounds, each timing online, offline and torch for
`seconds / rounds` apiece, so a machine that others share slows all three alike; each rate is
its updates over its time summed over the rounds.
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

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


class _Rate:
    """Updates and seconds of one of the three, summed over the rounds."""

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


def _torch_rate(exp: Experiment, obs_dim: int, act_dim: int) -> _Rate:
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

    return _Rate(step, lambda: done[0])


def bench_learner(seconds: float = 20.0, dataset: str | None = None, rounds: int = 4) -> LearnerBench:
    """Measure the three rates, interleaved; `dataset` is a dataset folder (default: a fresh smoke one)."""
    import torch

    from rllib_office.data.generate import generate_dataset
    from rllib_office.orchestration.training.algo_config import algorithm_config
    from rllib_office.ray_setup import init_ray

    init_ray()
    online = load_experiment(CONFIG_DIR / "experiments" / "online_sac.yaml")
    online = online.model_copy(update={"online": online.online.model_copy(update={"learning_starts_days": 256})})
    per_day = online.online.updates_per_day
    algos = []
    with tempfile.TemporaryDirectory() as tmp:
        try:
            algo = algorithm_config(online).build_algo()
            algos.append(algo)
            while len(algo.local_replay_buffer) < online.online.learning_starts_days:
                algo.train()
            rates = [_Rate(algo.train, lambda a=algo: len(a.day_log) * per_day)]
            data = dataset or str(generate_dataset("smoke", Path(tmp) / "smoke", progress=False))
            pre = load_experiment(CONFIG_DIR / "experiments" / "pretrain_sac.yaml", {"pretrain": {"dataset": data}})
            off = algorithm_config(pre).build_algo()
            algos.append(off)
            per_iter = pre.pretrain.updates_per_iteration
            rates.append(_Rate(off.train, lambda a=off: a.iteration * per_iter))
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
