"""`rllib-office bench learner`: the suite's RLlib SAC updates/s against a plain-torch SAC update.

All in one process, on the same networks (the experiment's `sac` block) and batch size:
- online: `OfficeSAC.train()` on the target office, one update per real day, everything
  included (env runner sampling, replay add and sample, learner, weight sync, evaluation);
- offline: `OfficeSAC.train()` on a dataset (sampling the in-memory offline input included);
- torch: `TorchSAC.update` on ready-made tensors (the ceiling: nothing but the arithmetic).
"""

from __future__ import annotations

import tempfile
import time
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from rllib_office.orchestration.experiment import Experiment, load_experiment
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


def _timed_updates(algo, seconds: float, count) -> float:
    """Updates per second of algo.train() over at least `seconds` (after a warm-up)."""
    for _ in range(3):
        algo.train()
    start, n0 = time.perf_counter(), count(algo)
    while time.perf_counter() - start < seconds:
        algo.train()
    return (count(algo) - n0) / (time.perf_counter() - start)


def _torch_updates_per_s(exp: Experiment, obs_dim: int, act_dim: int, seconds: float) -> float:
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
    start, done = time.perf_counter(), 0
    while time.perf_counter() - start < seconds:
        sac.update(batches[done % len(batches)])
        done += 1
    return done / (time.perf_counter() - start)


def bench_learner(seconds: float = 20.0, dataset: str | None = None) -> LearnerBench:
    """Measure the three rates; `dataset` is a dataset folder (default: a fresh smoke dataset)."""
    import torch

    from rllib_office.data.generate import generate_dataset
    from rllib_office.orchestration.algo_config import algorithm_config
    from rllib_office.ray_setup import init_ray

    init_ray()
    online = load_experiment(CONFIG_DIR / "experiments" / "online_sac.yaml")
    online = online.model_copy(update={"online": online.online.model_copy(update={"learning_starts_days": 256})})
    algo = algorithm_config(online).build_algo()
    try:
        while len(algo.local_replay_buffer) < online.online.learning_starts_days:
            algo.train()
        per_day = online.online.updates_per_day
        rllib_online = _timed_updates(algo, seconds, lambda a: len(a.day_log) * per_day)
    finally:
        algo.stop()

    with tempfile.TemporaryDirectory() as tmp:
        data = dataset or str(generate_dataset("smoke", Path(tmp) / "smoke", progress=False))
        pre = load_experiment(CONFIG_DIR / "experiments" / "pretrain_sac.yaml", {"pretrain": {"dataset": data}})
        algo = algorithm_config(pre).build_algo()
        try:
            per_iter = pre.pretrain.updates_per_iteration
            rllib_offline = _timed_updates(algo, seconds, lambda a: a.iteration * per_iter)
        finally:
            algo.stop()
    obs_dim = 10
    torch_rate = _torch_updates_per_s(online, obs_dim, 10, seconds)
    return LearnerBench(rllib_online, rllib_offline, torch_rate, online.sac.batch_size, torch.get_num_threads())
