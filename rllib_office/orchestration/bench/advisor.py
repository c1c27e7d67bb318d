"""`rllib-office bench advise`: the seconds one day's advice takes with a long meter log.

A state folder is made for the experiment and fed `days` days of its simulated office at once:
the points are those its protocol run deploys (the same controller and seed; the advisor's days
equal them, tests/test_advisor.py), exported by control.meter_export. Then the office logs one
more day (the advice's points) and one advice is timed: reading the whole log (`days` + 1 rows),
loading the state, replaying the new day and advising, in this process (`in_process_s`) and as
the command a building runs (`command_s`, a fresh Python: imports included). With `keep`, the
state folder and its log stay there (to profile the command on them: `python -X importtime -m
rllib_office advise KEEP/state --log KEEP/day_log.csv`).
"""

from __future__ import annotations

import resource
import shutil
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from rllib_office.control.meter_export import SimulatedMeter
from rllib_office.control.meter_log import write_day_log
from rllib_office.orchestration.advisor.advise import run_advice
from rllib_office.orchestration.advisor.state import init_state
from rllib_office.orchestration.config.experiment import Experiment


@dataclass(frozen=True)
class AdviseBench:
    kind: str
    scenario: str
    log_days: int
    in_process_s: float
    in_process_cpu_s: float
    command_s: float
    command_cpu_s: float


def bench_advise(exp: Experiment, days: int = 1000, keep: Path | None = None) -> AdviseBench:
    from rllib_office.orchestration.training.controllers import build_controller
    from rllib_office.orchestration.training.resolve import resolve

    loop = build_controller(resolve(exp))
    while len(loop.day_log) < days:
        loop.deploy_day()  # the protocol's days (no evaluations: they change no day)
    meter = SimulatedMeter({"scenario": exp.scenario, **exp.scenario_overrides}, exp.seed)
    logged = meter.deploy(loop.day_log.frame()["points"].iloc[0])
    for p in loop.day_log.frame()["points"].iloc[1:]:
        logged = logged.plus(meter.deploy(p))
    rtp = exp.office.tariffs is not None
    with tempfile.TemporaryDirectory() as tmp:
        folder, log = Path(tmp) / "state", Path(tmp) / "day_log.csv"
        init_state(folder, exp)
        write_day_log(logged, log)
        prices = meter.tomorrow_prices().tolist() if rtp else None
        advice = run_advice(folder, log, prices)  # the long log accepted
        logged = logged.plus(meter.deploy(np.asarray(advice.points)))
        write_day_log(logged, log)
        prices = meter.tomorrow_prices().tolist() if rtp else None
        start, cpu = time.perf_counter(), time.process_time()
        advice = run_advice(folder, log, prices)
        in_process, in_process_cpu = time.perf_counter() - start, time.process_time() - cpu
        logged = logged.plus(meter.deploy(np.asarray(advice.points)))
        write_day_log(logged, log)
        cmd = [sys.executable, "-m", "rllib_office", "advise", str(folder), "--log", str(log)]
        if prices is not None:
            cmd += ["--prices", ",".join(repr(p) for p in meter.tomorrow_prices().tolist())]
        start, child = time.perf_counter(), _children_cpu()
        subprocess.run(cmd, check=True, capture_output=True)
        command, command_cpu = time.perf_counter() - start, _children_cpu() - child
        if keep is not None:
            keep.mkdir(parents=True, exist_ok=True)
            shutil.copytree(folder, keep / folder.name)
            shutil.copy2(log, keep / log.name)
    return AdviseBench(exp.kind, exp.office.name, days + 1, in_process, in_process_cpu, command, command_cpu)


def _children_cpu() -> float:
    usage = resource.getrusage(resource.RUSAGE_CHILDREN)
    return usage.ru_utime + usage.ru_stime
