"""One learner fast path on and off in ONE process, in interleaved windows: what it saves.

    python scripts/fast_path_ab.py single_backward --mode online --seconds 5 --rounds 6
    python scripts/fast_path_ab.py single_backward --mode offline --seconds 6 --rounds 4

The flag is a class attribute of the suite's learner or module (`OfficeSACTorchLearner.single_backward`,
`SACMLPTorchRLModule.skip_terminal_targets`); the fast paths are exact (tests/test_learner_fast_paths.py),
so switching one between windows of the same run changes its speed and nothing else. Torch runs at
1 thread, as in a Tune trial. Online: `OfficeSAC.train()` of online_sac.yaml after its replay
warm-up (ms per iteration of 10 real days, one update each); offline: pretrain_sac.yaml on a
fresh smoke dataset (updates/s).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

import torch

from rllib_office.data.generate import generate_dataset
from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.orchestration.training.algo_config import algorithm_config
from rllib_office.paths import CONFIG_DIR
from rllib_office.ray_setup import init_ray
from rllib_office.rl.learner import OfficeSACTorchLearner
from rllib_office.rl.module import SACMLPTorchRLModule

OWNERS = (OfficeSACTorchLearner, SACMLPTorchRLModule)


def _owner(flag: str) -> type:
    for cls in OWNERS:
        if isinstance(getattr(cls, flag, None), bool):
            return cls
    names = sorted(k for cls in OWNERS for k, v in vars(cls).items() if isinstance(v, bool))
    raise SystemExit(f"no fast-path flag {flag!r}; one of {names}")


def _online() -> tuple[Any, Callable[[], int]]:
    """online_sac after its replay warm-up; work done: real days (one update each)."""
    exp = load_experiment(CONFIG_DIR / "experiments" / "online_sac.yaml")
    algo = algorithm_config(exp).build_algo()
    while len(algo.day_log) < exp.online.learning_starts_days + 50:
        algo.train()
    return algo, lambda: len(algo.day_log)


def _offline() -> tuple[Any, Callable[[], int]]:
    """pretrain_sac on a fresh smoke dataset; work done: updates."""
    data = str(generate_dataset("smoke", Path(tempfile.mkdtemp()) / "smoke", progress=False))
    exp = load_experiment(CONFIG_DIR / "experiments" / "pretrain_sac.yaml", {"pretrain": {"dataset": data}})
    algo = algorithm_config(exp).build_algo()
    for _ in range(3):
        algo.train()
    return algo, lambda: algo.iteration * exp.pretrain.updates_per_iteration


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("flag")
    parser.add_argument("--mode", choices=("online", "offline"), default="online")
    parser.add_argument("--seconds", type=float, default=5.0, help="each window")
    parser.add_argument("--rounds", type=int, default=6, help="on/off pairs, alternating which goes first")
    args = parser.parse_args()
    owner = _owner(args.flag)
    torch.set_num_threads(1)
    init_ray()
    algo, done = _online() if args.mode == "online" else _offline()
    work, seconds = {True: 0, False: 0}, {True: 0.0, False: 0.0}
    try:
        for r in range(args.rounds):
            for on in (True, False) if r % 2 == 0 else (False, True):
                setattr(owner, args.flag, on)
                start, n0 = time.perf_counter(), done()
                while time.perf_counter() - start < args.seconds:
                    algo.train()
                seconds[on] += time.perf_counter() - start
                work[on] += done() - n0
    finally:
        algo.stop()
    for on in (True, False):
        rate = work[on] / seconds[on]
        tail = f"{10_000 / rate:.1f} ms per iteration" if args.mode == "online" else f"{rate:.1f} updates/s"
        print(f"{owner.__name__}.{args.flag}={on}: {tail}")


if __name__ == "__main__":
    main()
