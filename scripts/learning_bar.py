"""How robust tests/test_learning.py's bar is: the policy's $/day over seeds, before training
and after 100 and 200 updates (the test's config and code). A benchmark: it prints figures.

    .venv/bin/python scripts/learning_bar.py [--seeds 10]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

from test_learning import learning_curve  # noqa: E402

from rllib_office.ray_setup import init_ray  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=10)
    args = parser.parse_args()
    init_ray(num_cpus=1)
    print("| seed | day 0 | 100 updates | 200 updates |\n|---|---|---|---|")
    for seed in range(args.seeds):
        day_0, (at_100, at_200) = learning_curve(seed, at=(100, 200))
        print(f"| {seed} | {day_0:.2f} | {at_100:.1f} | {at_200:.1f} |", flush=True)


if __name__ == "__main__":
    main()
