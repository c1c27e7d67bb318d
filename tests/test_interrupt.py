"""Ctrl-C on a run: Tune returns from fit() as if it were done; the run must not be summarized
as finished (a half-trained pretraining would pass as `init_from`). The same command resumes it."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

pytestmark = pytest.mark.slow  # a sweep interrupted by Ctrl-C and resumed

EXPERIMENTS = Path(__file__).resolve().parents[1] / "tune_configs" / "experiments"


def test_ctrl_c_leaves_an_unfinished_run_that_the_same_command_resumes(tmp_path):
    run = tmp_path / "run"
    cmd = [sys.executable, "-m", "rllib_office.cli", "train", str(EXPERIMENTS / "online_sac_smoke.yaml"),
           "--out", str(run), "--num-cpus", "2", "--set", "online.real_days=200",
           "--set", "online.checkpoint_every_iterations=4"]  # fmt: skip
    env = {**os.environ, "RAY_ADDRESS": ""}
    first = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                             env=env)  # fmt: skip
    deadline = time.time() + 300
    while not list(run.glob("tune/*/*/checkpoint_*")) and time.time() < deadline and first.poll() is None:
        time.sleep(0.5)
    assert first.poll() is None, "the run ended before it could be interrupted"
    os.kill(first.pid, signal.SIGINT)  # what Ctrl-C sends the command (its own process)
    _, err = first.communicate(timeout=300)
    assert first.returncode == 1, err[-2000:]
    assert "run the same command again to resume" in err
    assert not (run / "summary.json").exists()
    second = subprocess.run(cmd, capture_output=True, text=True, timeout=600, env=env)
    assert second.returncode == 0, second.stderr[-2000:]
    assert pd.read_parquet(run / "days.parquet")["day"].tolist() == list(range(200))
    assert json.loads((run / "summary.json").read_text())["real_days"] == 200
