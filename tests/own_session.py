"""Subprocesses of the tests, each in a session of its own: the kill-and-resume tests' training
runs, and the advisor's command in a fresh Python (`advise_in_fresh_python`).

A run starts Ray (raylet, GCS, workers), and Ray's raylet signals process groups when it cleans
workers up. A child left in pytest's own process group shares it with pytest, so a group-wide
SIGTERM sent for the child's sake would reach pytest too, which Ray's driver handler (installed by
the session fixture's ray.init) turns into `SystemExit: 15`. Each child here leads its own
session, and only that group is ever signalled.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd


def start(cmd: list[str], env: dict[str, str], **kwargs) -> subprocess.Popen:
    """The command as the leader of a new session (its pgid is its pid)."""
    return subprocess.Popen(cmd, start_new_session=True, env=env, **kwargs)


def kill(proc: subprocess.Popen, sig: int = signal.SIGKILL) -> None:
    """Signal the child's group (the child and the Ray processes it started) and reap the child."""
    try:
        os.killpg(proc.pid, sig)
    except ProcessLookupError:
        pass
    proc.wait()


def run(cmd: list[str], env: dict[str, str], timeout: float) -> subprocess.CompletedProcess:
    """subprocess.run in a session of its own; on timeout its whole group is killed, then raised."""
    proc = start(cmd, env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    try:
        out, err = proc.communicate(timeout=timeout)
    except subprocess.TimeoutExpired:
        kill(proc)
        raise
    return subprocess.CompletedProcess(cmd, proc.returncode, out, err)


def advise_in_fresh_python(args: list[str], timeout: float = 300) -> tuple[list[str], set[str], bool]:
    """`rllib-office advise ARGS` in a fresh Python, as the console script runs it (runpy of the
    package's __main__): its stdout lines, the modules it loaded, and whether Ray was started. A
    failed command fails the test with its stderr's tail."""
    code = (
        "import json, runpy, sys\n"
        f"sys.argv = ['rllib-office', 'advise', *{[str(a) for a in args]!r}]\n"
        "try:\n"
        "    runpy.run_module('rllib_office', run_name='__main__')\n"
        "except SystemExit as exc:\n"
        "    assert not exc.code, exc.code\n"
        "loaded = sorted(sys.modules)\n"
        "started = 'ray' in sys.modules and sys.modules['ray'].is_initialized()\n"
        "print(json.dumps({'modules': loaded, 'ray_started': started}))\n"
    )
    out = run([sys.executable, "-c", code], dict(os.environ), timeout)
    assert out.returncode == 0, out.stderr[-2000:]
    *lines, last = out.stdout.strip().splitlines()
    loaded = json.loads(last)
    return lines, set(loaded["modules"]), bool(loaded["ray_started"])


def loaded_of(modules: set[str], packages: tuple[str, ...]) -> list[str]:
    """The modules of `packages` (each package or any of its submodules) among `modules`."""
    return sorted(m for m in modules if any(m == p or m.startswith(p + ".") for p in packages))


# The kill tests keep every checkpoint. Tune 2.60 deletes a trial's oldest kept checkpoint when a
# new one registers and saves its experiment state (what a restore reads) a moment later; a kill in
# between leaves a state naming a deleted checkpoint, and the restore fails ("Could not recover
# from checkpoint as it does not exist on storage anymore", seen once in a clean clone with
# checkpoints_to_keep 2 and one checkpoint per iteration). That is Tune's race, not the suite's.
KEEP_ALL = 1_000


def saved_trials(experiment: Path) -> list[dict]:
    """What Tune's last saved experiment state (throttled; TUNE_GLOBAL_CHECKPOINT_S) says of each
    trial: {"status", "iteration", "since_restore"}. Read from the state's content, not from file times: a restore
    starts from what this file registers, nothing else. A file caught mid-write reads as empty."""
    states = sorted(experiment.glob("experiment_state-*.json"))
    if not states:
        return []
    try:
        data = json.loads(states[-1].read_text())
    except (OSError, ValueError):
        return []
    trials = []
    for spec, runtime in data.get("trial_data", []):
        spec = json.loads(spec) if isinstance(spec, str) else spec
        runtime = json.loads(runtime) if isinstance(runtime, str) else runtime
        last = runtime.get("last_result") or {}
        iteration = int(last.get("training_iteration", 0))
        since = int(last.get("iterations_since_restore", iteration))
        trials.append({"status": spec.get("status"), "iteration": iteration, "since_restore": since})
    return trials


def restorable(trial: dict, checkpoint_every: int) -> bool:
    """A running trial whose saved state has seen the result of its second checkpoint's iteration.
    Tune registers a checkpoint after the result it comes with (the save is scheduled on that
    result), so a state that has only seen the first checkpoint's result may not hold it yet."""
    return trial["status"] == "RUNNING" and trial["iteration"] >= 2 * checkpoint_every


def kill_once_restorable(
    cmd: list[str], env: dict[str, str], run: Path, checkpoint_every: int, timeout: float = 240
) -> None:
    """Start a `train` command, wait until Tune's saved state registers a checkpoint of the run
    (`run/tune/NAME`), then SIGKILL its session: the same command must then resume from there."""
    first = start(cmd, env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    try:
        deadline = time.time() + timeout
        while time.time() < deadline and first.poll() is None:
            saved = [t for e in run.glob("tune/*") if e.is_dir() for t in saved_trials(e)]
            if any(restorable(t, checkpoint_every) for t in saved):
                break
            time.sleep(0.5)
        assert first.poll() is None, "the run ended before it could be killed"
    finally:
        kill(first)  # its session only: never pytest's own process group


def assert_the_uninterrupted_days(resumed: Path, whole: Path) -> None:
    """The resumed run's day table (`resumed/days.parquet`) is the uninterrupted run's, day for
    day: the same days, the same points (bit for bit) and the same bills (exactly). Both are
    checked: a bill can repeat under other points (a response that ranks the hours)."""
    days, want = pd.read_parquet(resumed / "days.parquet"), pd.read_parquet(whole / "days.parquet")
    assert days["day"].tolist() == want["day"].tolist()
    same = [np.array_equal(a, b) for a, b in zip(days["points"], want["points"], strict=True)]
    assert all(same), f"the resumed run deployed other points from day {same.index(False)} on"
    bills = [a == b for a, b in zip(days["cost_usd"], want["cost_usd"], strict=True)]
    assert all(bills), f"the resumed run was billed otherwise from day {bills.index(False)} on"


class _Guarded:
    """A day policy whose every method call runs with the simulator guard up (`guard_simulator`)."""

    def __init__(self, policy, inside: dict[str, bool]) -> None:
        self.policy, self._inside = policy, inside

    def __getattr__(self, name):
        attr = getattr(self.policy, name)
        if not callable(attr):
            return attr

        def inner(*args, **kwargs):
            self._inside["policy"] = True
            try:
                return attr(*args, **kwargs)
            finally:
                self._inside["policy"] = False

        return inner


def guard_simulator(monkeypatch, policy) -> tuple[_Guarded, dict[str, int]]:
    """`policy` wrapped so that, while any of its methods runs (next_day, observe, best_action,
    metrics), a call of the workers' response, of the oracle or of a baseline search raises; the
    office's own days still call them, counted in the returned dict's `office`."""
    from rllib_office.sim import baselines, oracle
    from rllib_office.sim.office import Office

    calls = {"office": 0}
    inside = {"policy": False}

    def guard(name, original):
        def guarded(*args, **kwargs):
            if inside["policy"]:
                raise AssertionError(f"the policy called {name}")
            calls["office"] += 1
            return original(*args, **kwargs)

        return guarded

    for owner, names in (
        (Office, ("mean_demand", "realized_mean", "evaluate", "cost_per_day", "baseline_mean", "baseline_day")),
        (baselines, ("oracle", "all_baselines", "tou", "flat")),
        (oracle, ("search_for", "exhaustive_many")),
    ):
        for name in names:
            monkeypatch.setattr(owner, name, guard(name, getattr(owner, name)))
    return _Guarded(policy, inside), calls
