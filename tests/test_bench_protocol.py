"""The plain-torch loop of `bench protocol` follows the suite's schedule (it is a benchmark's
reference: if it did other work, the ratio would mean nothing). No timing is asserted."""

from __future__ import annotations

from rllib_office.orchestration.bench.protocol import torch_protocol
from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.paths import CONFIG_DIR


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
