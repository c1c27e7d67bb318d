"""The plain-torch loop of `bench protocol` follows the suite's schedule (it is a benchmark's
reference: if it did other work, the ratio would mean nothing). No timing is asserted."""

from __future__ import annotations

import pytest

from rllib_office.orchestration.bench.protocol import torch_protocol
from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.paths import CONFIG_DIR

pytestmark = pytest.mark.slow  # each test runs the SAC protocol or the torch reference for hundreds of days


def test_torch_protocol_deploys_the_days_and_takes_the_suites_updates():
    exp = load_experiment(
        CONFIG_DIR / "experiments" / "online_sac.yaml",
        {"online": {"real_days": 60, "learning_starts_days": 25, "eval_every_days": 20}, "sac": {"batch_size": 32}},
    )
    seconds, days, updates = torch_protocol(exp)
    assert days == 60 and seconds > 0
    # As OfficeSAC: updates start in the iteration that brings the buffer to >= 25 days (30),
    # then updates_per_day (1) per real day of each iteration: 4 iterations of 10.
    assert updates == 40


def test_the_suites_cpu_time_is_read_from_its_trial_process(ray_session, tmp_path):
    """The bench finds the Tune trial's process by name: when the trainable was renamed the CPU
    column read NaN for every run, silently."""
    import math

    from rllib_office.orchestration.bench.protocol import _suite_run

    exp = load_experiment(CONFIG_DIR / "experiments" / "online_sac_smoke.yaml")
    wall, cpu = _suite_run(exp, tmp_path / "run")
    assert wall > 0 and math.isfinite(cpu) and cpu > 0, (wall, cpu)


def test_the_plain_torch_reference_learns():
    """The speed ceiling must be a SAC that learns, or a broken update would read as a fast one:
    on a one-step bandit whose reward peaks at a = 0.5, its deterministic action goes there."""
    import numpy as np
    import torch

    from rllib_office.rl.torch_reference import TorchSAC

    torch.manual_seed(0)
    sac = TorchSAC(3, 2, [64, 64], "tanh", 3e-3, 0.99, 0.005)
    rng = np.random.default_rng(0)
    for _ in range(400):
        obs = torch.as_tensor(rng.random((128, 3), np.float32))
        act = torch.as_tensor(rng.uniform(-1, 1, (128, 2)).astype(np.float32))
        reward = -((act - 0.5) ** 2).sum(-1)
        sac.update({"obs": obs, "actions": act, "rewards": reward, "new_obs": obs, "terminateds": torch.ones(128)})
    with torch.no_grad():
        mean, _ = sac.actor(torch.as_tensor(rng.random((16, 3), np.float32))).chunk(2, -1)
    assert torch.all((torch.tanh(mean) - 0.5).abs() < 0.1), torch.tanh(mean)
