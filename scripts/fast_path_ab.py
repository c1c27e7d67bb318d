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
from pathlib import Path

import torch

from rllib_office.data.generate import generate_dataset
from rllib_office.orchestration.bench.learner import Rate, offline_algo, online_algo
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
    with tempfile.TemporaryDirectory() as tmp:
        if args.mode == "online":
            _, algo, updates = online_algo()
        else:
            _, algo, updates = offline_algo(str(generate_dataset("smoke", Path(tmp) / "smoke", progress=False)))

        def step(on: bool) -> None:
            setattr(owner, args.flag, on)
            algo.train()

        try:
            for _ in range(3):  # the first calls (lazy set-up) in neither window
                algo.train()
            rates = {on: Rate(lambda on=on: step(on), updates) for on in (True, False)}
            for r in range(args.rounds):
                for on in (True, False) if r % 2 == 0 else (False, True):
                    rates[on].run(args.seconds)
        finally:
            algo.stop()
    for on, rate in rates.items():
        tail = f"{10_000 / rate.per_s:.1f} ms per iteration" if args.mode == "online" else f"{rate.per_s:.1f} updates/s"
        print(f"{owner.__name__}.{args.flag}={on}: {tail}")


if __name__ == "__main__":
    main()
