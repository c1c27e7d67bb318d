"""Faults a cluster meets, and the sweep finishing through them with every day once:

- a worker node lost mid-sweep: a real two-node Ray on 127.0.0.1 (test_cluster's fixture: a temp
  dir, token and free ports of its own), the worker node's processes SIGKILLed by pid while a
  trial runs there; Tune restores that trial from its last checkpoint on the head node;
- the storage endpoint gone for a while: the moto S3 server (tests/moto_s3.py, the storage
  tests' fixture) stopped mid-sweep and started again on the same port.

Each compares every trial's day table with an uninterrupted run's, day for day.
"""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import own_session
import pandas as pd
import pytest
import yaml
from moto_s3 import BUCKET
from test_cluster import BIN, ROOT, _pids_of, two_nodes  # noqa: F401 (two_nodes: the fixture)

from rllib_office.errors import ConfigError
from rllib_office.orchestration.config.faults import DEFAULT_MAX_FAILURES

SAC_DAYS, BLACKBOX_DAYS = 60, 40
# The lost-node sweep's SAC trials: long enough that one is still running on the worker node past
# its second checkpoint when the test looks (at 60 days a quiet machine finished them first).
LOST_NODE_SAC_DAYS = 300
DAYS_PER_ITERATION = 10  # both kinds' (tune_configs/experiments/online_sac.yaml, blackbox_protocol.yaml)
CHECKPOINT_EVERY = 1  # iterations: a lost trial restores from its last 10 days at most
OUTAGE_S = 8.0  # the storage outage the sweep rides out (Tune restarts the trials it failed)


def _experiments(sac_days: int = SAC_DAYS) -> list[dict]:
    """SAC smoke and random search, shortened, a checkpoint every iteration (all kept)."""
    keep = {"checkpoint_every_iterations": CHECKPOINT_EVERY}
    sac = {"real_days": sac_days, "learning_starts_days": 20, "eval_every_days": 30, **keep,
           "checkpoints_to_keep": own_session.KEEP_ALL}  # fmt: skip
    return [
        {"config": "online_sac_smoke", "overrides": {"online": sac}},
        {"config": "random_search_smoke", "overrides": {"blackbox": {"real_days": BLACKBOX_DAYS, **keep}}},
    ]


def _fault_sweep(path: Path, name: str, sac_days: int = SAC_DAYS) -> Path:
    """4 trials: both kinds, 2 seeds each, one trial a node (1 CPU each)."""
    data = {"name": name, "experiments": _experiments(sac_days), "grid": {"seed": [0, 1]}, "max_concurrent_trials": 2,
            "resources_per_trial": {"cpu": 1}}  # fmt: skip
    path.write_text(yaml.safe_dump(data))
    return path


def _gcs_address(root: Path) -> str:
    """The head's GCS address, as `ray start --head` wrote it into its temp dir."""
    return (root / "head" / "ray_current_cluster").read_text().split()[0]


def _last_result(trial_dir: Path) -> dict:
    from rllib_office.orchestration.training.tune_files import RESULT_FILE, read_results

    results = read_results(trial_dir / RESULT_FILE)
    return results[-1] if results else {}


def test_max_failures_defaults_to_a_cluster_policy_and_is_validated():
    from rllib_office.orchestration.config.experiment import load_experiment
    from rllib_office.orchestration.config.sweep import load_sweep

    assert load_sweep("quickstart").sweep.max_failures == DEFAULT_MAX_FAILURES == 3
    assert load_experiment("online_sac_smoke").max_failures == DEFAULT_MAX_FAILURES
    assert load_sweep("quickstart", {"max_failures": 0}).sweep.max_failures == 0
    with pytest.raises(ConfigError, match=r"max_failures: Input should be greater than or equal to 0"):
        load_sweep("quickstart", {"max_failures": -1})
    with pytest.raises(ConfigError, match=r"^experiment 'online_sac_smoke': max_failures: .*integer"):
        load_experiment("online_sac_smoke", {"max_failures": "often"})


def test_a_restore_is_read_from_the_trials_own_result_and_said_in_one_line():
    from rllib_office.orchestration.training.faults import not_restored, restore_line, restore_metrics, restore_record

    assert restore_record({**not_restored(), "node_id": "b"}, "node_id") is None  # ran through in one go
    after = restore_metrics("/s/trial/checkpoint_000004", {"training_iteration": 5, "node_id": "a"}, "node_id")
    record = restore_record({**after, "node_id": "b"}, "node_id")
    assert record == {"checkpoint": "checkpoint_000004", "iteration": 5, "from_node": "a", "node": "b"}
    assert restore_line("T", record) == (
        "T: restored from checkpoint_000004 (written on node a) at iteration 5, finished on node b, another node"
    )


def test_a_checkpoint_with_a_file_missing_in_the_storage_fails_its_save(tmp_path):
    """pyarrow can drop a failed S3 upload of one file and report the copy done; the trial's save
    checks the stored checkpoint against what it wrote, so Tune never registers such a one."""
    import pyarrow.fs as pafs

    from rllib_office.orchestration.training.faults import check_stored, written_files

    local, stored = tmp_path / "local", tmp_path / "stored"
    for root in (local, stored):
        (root / "module").mkdir(parents=True)
        (root / "days.parquet").write_bytes(b"d" * 100)
        (root / "module" / "state.pkl").write_bytes(b"s" * 10)
    written = written_files(local)
    assert written == {"days.parquet": 100, "module/state.pkl": 10}
    check_stored(pafs.LocalFileSystem(), str(stored), written)
    (stored / "module" / "state.pkl").write_bytes(b"s" * 5)  # cut short
    with pytest.raises(OSError, match=r"1 of 2 files did not reach the storage \(\['module/state.pkl'\]\)"):
        check_stored(pafs.LocalFileSystem(), str(stored), written)
    (stored / "days.parquet").unlink()
    with pytest.raises(OSError, match=r"2 of 2 files"):
        check_stored(pafs.LocalFileSystem(), str(stored), written)


def test_storage_that_stays_away_fails_in_one_line_after_the_retry_window(monkeypatch):
    from rllib_office.storage import RETRY_ENV, StorageUnavailable, retrying

    calls = []

    def down() -> None:
        calls.append(time.monotonic())
        raise OSError("AWS Error NETWORK_CONNECTION during PutObject operation:\n curlCode: 7")

    monkeypatch.setenv(RETRY_ENV, "2.5")
    with pytest.raises(StorageUnavailable, match=r"^s3://b/k: upload failed for 2 s \(AWS Error .* curlCode: 7\)$"):
        retrying("s3://b/k", "upload", down)
    assert len(calls) == 2 and calls[1] - calls[0] >= 1.0  # tried again after a pause, then gave up
    answers = iter([OSError("down"), "up"])

    def flaky() -> str:
        answer = next(answers)
        if isinstance(answer, Exception):
            raise answer
        return answer

    assert retrying("s3://b/k", "lookup", flaky) == "up"  # an endpoint back within the window: no error
    monkeypatch.setenv(RETRY_ENV, "soon")
    with pytest.raises(ConfigError, match=r"RLLIB_OFFICE_STORAGE_RETRY_S: seconds"):
        retrying("s3://b/k", "upload", down)


@pytest.mark.slow
@pytest.mark.timeout(1200)
def test_a_sweep_that_loses_its_worker_node_finishes_on_the_head_with_every_day_once(two_nodes, tmp_path):  # noqa: F811
    env, _, root = two_nodes
    env = {**env, "RAY_ADDRESS": _gcs_address(root)}
    worker = str(root / "worker")  # every process of the worker node names its temp dir, or descends from one that does
    cli = [sys.executable, "-m", "rllib_office.cli"]

    out = root / "lost"
    log = tmp_path / "lost.log"
    cmd = [*cli, "sweep", str(_fault_sweep(tmp_path / "lost.yaml", "lost", LOST_NODE_SAC_DAYS)), "--out", str(out)]
    driver = own_session.start(cmd, env, cwd=ROOT, stdout=open(log, "w"), stderr=subprocess.STDOUT)
    killed: dict = {}
    try:
        # A trial on the worker node (its actor's pid is one of the worker node's processes) past
        # its second checkpoint: Tune has registered its first by then.
        deadline = time.time() + 500
        while driver.poll() is None and time.time() < deadline and not killed:
            on_worker = _pids_of(worker)
            for trial_dir in sorted(out.glob("SweepTrial_*")):
                last = _last_result(trial_dir)
                running = last.get("pid") in on_worker and not last.get("done")
                if running and last.get("training_iteration", 0) >= 2 * CHECKPOINT_EVERY:
                    killed = {"trial": trial_dir.name, "node": last["node_id"], "iteration": last["training_iteration"]}
                    break
            time.sleep(0.2)
        assert killed, log.read_text()[-3000:]
        for pid in _pids_of(worker):  # the worker node's raylet, its agents and workers (the trial's actor)
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        driver.wait(timeout=600)
    finally:
        own_session.kill(driver)
    text = log.read_text()
    assert driver.returncode == 0, text[-4000:]
    assert not _pids_of(worker)

    trials = json.loads((out / "trials.json").read_text())
    assert len(trials) == 4 and all(t["status"] == "finished" for t in trials), trials
    lost = next(t for t in trials if t["trial"] == killed["trial"])
    r = lost["restore"]
    assert r is not None, (killed, trials)
    assert r["from_node"] == killed["node"] and r["node"] != killed["node"]  # written on the worker, ended on the head
    assert r["iteration"] >= 1 and r["checkpoint"] == f"checkpoint_{r['iteration'] - 1:06d}"
    assert f"{lost['trial']}: restored from {r['checkpoint']}" in text  # the sweep's output says so
    for t in trials:
        days = pd.read_parquet(out / t["trial"] / "days.parquet")["day"].tolist()
        want = LOST_NODE_SAC_DAYS if t["experiment"].startswith("online_sac") else BLACKBOX_DAYS
        assert days == list(range(want)), t["trial"]  # each day exactly once

    # The uninterrupted run of each restored trial: `train` of its experiment.json, on the head node.
    for t in trials:
        if t["restore"] is None:
            continue  # it ran through in one go: it is its own uninterrupted run
        config = tmp_path / f"{t['trial']}.yaml"
        config.write_text((out / t["trial"] / "experiment.json").read_text())  # JSON is YAML
        whole = root / "whole" / t["trial"]
        ref = own_session.run([*cli, "train", str(config), "--out", str(whole)], env, 600)
        assert ref.returncode == 0, ref.stderr[-3000:]
        own_session.assert_the_uninterrupted_days(out / t["trial"], whole)  # day for day, bill for bill

    report = subprocess.run([*cli, "report", str(out)], env=env, cwd=ROOT, capture_output=True, text=True,
                            timeout=300)  # fmt: skip
    assert report.returncode == 0, report.stderr[-3000:]
    md = (out / "report" / "results.md").read_text()
    assert f"- {lost['trial']}: restored from {r['checkpoint']} (written on node {killed['node']})" in md


def _keys(env: dict[str, str], uri: str) -> list[str]:
    """Every file under a URI, relative to it ([] while the server is down)."""
    import pyarrow.fs as pafs

    fs = pafs.S3FileSystem(
        endpoint_override=env["AWS_ENDPOINT_URL"],
        access_key=env["AWS_ACCESS_KEY_ID"],
        secret_key=env["AWS_SECRET_ACCESS_KEY"],
        region=env["AWS_DEFAULT_REGION"],
        retry_strategy=pafs.AwsStandardS3RetryStrategy(1),
    )
    root = uri.removeprefix("s3://")
    try:
        infos = fs.get_file_info(pafs.FileSelector(root, recursive=True, allow_not_found=True))
    except OSError:
        return []
    return sorted(i.path[len(root) + 1 :] for i in infos if i.type == pafs.FileType.File)


def _outage_sweep(tmp_path: Path, out: str) -> list[str]:
    """The `sweep` command of the outage tests: both kinds, one seed, side by side, into `out`."""
    data = {"name": "outage", "experiments": _experiments(), "grid": {"seed": [0]}, "max_concurrent_trials": 2}
    path = tmp_path / "s.yaml"
    path.write_text(yaml.safe_dump(data))
    return [sys.executable, "-m", "rllib_office.cli", "sweep", str(path), "--out", out, "--num-cpus", "2"]


RAY_START_TIMED_OUT = "The current node timed out during startup"  # ray/_private/node.py: a fixed 30 s


def _started(cmd: list[str], env: dict[str, str], uri: str, log: Path, part: str = "/checkpoint_000002/"):
    """The command, started, once a file whose key holds `part` is in the bucket (a trial's third
    checkpoint). On a loaded machine Ray's own start can miss its fixed 30 s before anything is
    written: such a start is tried again, up to 3 times."""
    for _ in range(3):
        proc = own_session.start(cmd, env, cwd=ROOT, stdout=open(log, "w"), stderr=subprocess.STDOUT)
        deadline = time.time() + 400
        while proc.poll() is None and time.time() < deadline:
            if any(part in k for k in _keys(env, uri)):
                return proc
            time.sleep(0.3)
        own_session.kill(proc)
        if RAY_START_TIMED_OUT not in log.read_text():
            break
    raise AssertionError(f"no {part} in {uri}: {log.read_text()[-3000:]}")


def _run(cmd: list[str], env: dict[str, str], timeout: float) -> subprocess.CompletedProcess:
    """own_session.run, tried again where Ray's own start missed its 30 s (as `_started`)."""
    for _ in range(3):
        done = own_session.run(cmd, env, timeout=timeout)
        if done.returncode == 0 or RAY_START_TIMED_OUT not in done.stderr:
            break
    return done


def _assert_whole_in_the_bucket(env: dict[str, str], out: str) -> None:
    """Both trials finished; each trial's tables and summary are in the bucket, every day once;
    its checkpoints are numbered without a gap, each with the same files as the first."""
    import shutil

    from rllib_office.storage import STAGE_ENV, local_copy

    shutil.rmtree(env[STAGE_ENV], ignore_errors=True)  # read the bucket, not this machine's mirror of it
    keys = _keys(env, out)
    trials = json.loads(local_copy(f"{out}/trials.json").read_text())
    assert sorted(t["experiment"] for t in trials) == ["online_sac_smoke",
                                                     "random_search_smoke"]  # fmt: skip
    assert all(t["status"] == "finished" for t in trials), trials
    assert len({k.split("/")[0] for k in keys if k.startswith("SweepTrial_")}) == 2, keys  # no trial twice
    for t in trials:
        for name in ("days.parquet", "evals.parquet", "summary.json", "experiment.json", "trial.json"):
            assert f"{t['trial']}/{name}" in keys, (t["trial"], name)
        days = pd.read_parquet(local_copy(f"{out}/{t['trial']}/days.parquet"))["day"].tolist()
        want = SAC_DAYS if t["experiment"] == "online_sac_smoke" else BLACKBOX_DAYS
        assert days == list(range(want)), t["trial"]  # no day lost, none twice
        ckpts: dict[str, set[str]] = {}
        for k in keys:
            parts = k.split("/")
            if parts[0] == t["trial"] and parts[1].startswith("checkpoint_"):
                ckpts.setdefault(parts[1], set()).add("/".join(parts[2:]))
        names = sorted(ckpts)
        assert names == [f"checkpoint_{i:06d}" for i in range(want // DAYS_PER_ITERATION)], names  # one an iteration
        whole = set.union(*ckpts.values())
        missing = {n: sorted(whole - f) for n, f in ckpts.items() if f != whole}
        assert not missing, f"{t['trial']}: checkpoints missing files in the bucket: {missing}"
        summary = json.loads(local_copy(f"{out}/{t['trial']}/summary.json").read_text())
        assert summary["checkpoint"] == f"{out}/{t['trial']}/{names[-1]}"


@pytest.mark.slow
@pytest.mark.timeout(900)
def test_a_sweep_through_a_storage_outage_of_seconds_finishes_with_everything_in_the_bucket_once(moto_s3, tmp_path):
    env = {**os.environ, **moto_s3.env, "RAY_ADDRESS": ""}
    out = f"s3://{BUCKET}/sweeps/outage"
    cmd = _outage_sweep(tmp_path, out)
    log = tmp_path / "sweep.log"
    proc = _started(cmd, env, out, log)
    try:
        moto_s3.stop()
        time.sleep(OUTAGE_S)
        moto_s3.start()
        proc.wait(timeout=600)
    finally:
        own_session.kill(proc)
    text = log.read_text()
    assert proc.returncode == 0, text[-4000:]
    assert "NETWORK_CONNECTION" in text  # the sweep met the outage (a checkpoint's upload, Tune's state)
    _assert_whole_in_the_bucket(env, out)


@pytest.mark.slow
@pytest.mark.timeout(1200)
def test_an_outage_past_the_retries_fails_in_one_line_and_resume_completes(moto_s3, tmp_path):
    env = {**os.environ, **moto_s3.env, "RAY_ADDRESS": "", "RLLIB_OFFICE_STORAGE_RETRY_S": "3"}
    out = f"s3://{BUCKET}/sweeps/outage"
    cmd = _outage_sweep(tmp_path, out)
    log = tmp_path / "sweep.log"
    proc = _started(cmd, env, out, log)
    try:
        moto_s3.stop()  # until the command gives up
        proc.wait(timeout=600)
    finally:
        own_session.kill(proc)
    text = log.read_text()
    assert proc.returncode == 1, text[-4000:]
    said = [line for line in text.splitlines() if line.startswith("rllib-office: ")]
    assert len(said) == 1 and "--resume" in said[0] and out in said[0], text[-3000:]  # one line: what to run
    moto_s3.start()
    resumed = _run([*cmd, "--resume"], env, timeout=600)
    assert resumed.returncode == 0, resumed.stderr[-4000:]
    _assert_whole_in_the_bucket(env, out)
