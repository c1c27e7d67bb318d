"""A rehearsal of the advisor on a simulated office: each day the office (control.meter_export,
seeded with the experiment's seed as the protocol seeds its target office) deploys the advised
points and exports its meter log, and the advisor reads that log and advises the next day, as a
building and its manager would. The advisor's days are then the protocol's run of the same
controller and seed, day for day (tests/test_advisor.py holds it so for 200 days)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from rllib_office.control.meter_export import SimulatedMeter
from rllib_office.control.meter_log import MeterDays, write_day_log
from rllib_office.errors import ConfigError
from rllib_office.orchestration.advisor.advise import Advice, run_advice
from rllib_office.orchestration.advisor.state import load_experiment_of, load_state
from rllib_office.progress import progress_bar


def rehearse(folder: str | Path, days: int, log: str | Path, progress: bool = True) -> Advice:
    """`days` days of the state folder's office, simulated, through its advisor; the meter log is
    rewritten whole each day (the whole export, as a meter gives it); returns the last advice."""
    if days < 1:
        raise ConfigError(f"--days: 1 or more (got {days})")
    exp = load_experiment_of(folder)
    if len(load_state(folder).days):
        raise ConfigError(f"{folder}: holds accepted days; a rehearsal starts from a fresh state (advise-init)")
    meter = SimulatedMeter({"scenario": exp.scenario, **exp.scenario_overrides}, exp.seed)
    rtp = exp.office.tariffs is not None

    def prices() -> list[float] | None:
        return meter.tomorrow_prices().tolist() if rtp else None

    advice = run_advice(folder, None, prices())
    logged = MeterDays.empty()
    bar = progress_bar(days, "rehearsal", "day", disable=not progress)
    for _ in range(days):
        logged = logged.plus(meter.deploy(np.asarray(advice.points, np.float64)))
        write_day_log(logged, log)
        advice = run_advice(folder, log, prices())
        bar.update(1)
    bar.close()
    return advice
