"""Results on a cluster's storage: `--out s3://...` end to end, against an S3-compatible server
(moto's) started here on 127.0.0.1: a dataset made into the bucket, a sweep whose pretraining
reads it from there, interrupted and resumed from the bucket alone, and its report read back."""

from __future__ import annotations

import json
import os
import signal
import sys
import time
from pathlib import Path

import own_session
import pandas as pd
import pytest
import yaml
from moto_s3 import BUCKET

from rllib_office.storage import STAGE_ENV, exists, is_uri, local_copy, location

DAYS = 250  # per trial: long enough that the poll sees a trial mid-run (interrupted at day 60)


@pytest.fixture
def s3(moto_s3) -> dict[str, str]:
    """The moto server's environment (tests/moto_s3.py): one bucket, the mirror under tmp_path."""
    return moto_s3.env


def _keys(uri: str) -> list[str]:
    """Every file under a URI, relative to it."""
    import pyarrow.fs as pafs

    fs, root = pafs.FileSystem.from_uri(uri)
    infos = fs.get_file_info(pafs.FileSelector(root, recursive=True, allow_not_found=True))
    return sorted(i.path[len(root) + 1 :] for i in infos if i.type == pafs.FileType.File)


def test_uris_and_paths_are_told_apart():
    assert is_uri("s3://bucket/key") and is_uri("gs://b/k") and not is_uri("file:///tmp/x")
    assert not is_uri("results/sweeps/x") and not is_uri(Path("/tmp/s3:/x"))


def test_push_and_pull_round_trip_without_checkpoints(s3, tmp_path):
    loc = location(f"s3://{BUCKET}/sweeps/t")
    assert loc.local == Path(s3[STAGE_ENV]) / "s3" / BUCKET / "sweeps" / "t"
    (loc.local / "trial" / "checkpoint_000001").mkdir(parents=True)
    (loc.local / "trial" / "checkpoint_000001" / "state.pkl").write_bytes(b"big")
    (loc.local / "trial" / "summary.json").write_text("{}")
    (loc.local / "sweep.json").write_text('{"a": 1}')
    loc.push()
    assert _keys(loc.uri) == ["sweep.json", "trial/summary.json"]  # checkpoints are Tune's to write
    (loc.local / "sweep.json").write_text("stale")
    loc.pull()  # a fresh mirror of what the bucket holds
    assert (loc.local / "sweep.json").read_text() == '{"a": 1}'
    assert not (loc.local / "trial" / "checkpoint_000001").exists()
    assert json.loads(local_copy(f"{loc.uri}/sweep.json").read_text()) == {"a": 1}
    assert exists(f"{loc.uri}/trial") and not exists(f"{loc.uri}/nothing")
    assert location(tmp_path / "x").uri is None and location(tmp_path / "x").ref == str(tmp_path / "x")


def _sweep_yaml(tmp_path: Path, dataset: str) -> Path:
    """Online SAC and Offline-Online SAC with balanced replay (it reads the pretraining's
    experiment.json and dataset through the bucket), one after the other, after a pretraining."""
    data = {
        "name": "s3",
        "experiments": [
            {"config": "online_sac_smoke", "label": "Online SAC"},
            {
                "config": "offline_online_sac_smoke",
                "label": "Offline-Online SAC",
                "overrides": {"online": {"offline_fraction": 0.5}},
            },
        ],
        "overrides": {
            "online": {"real_days": DAYS, "checkpoint_every_iterations": 2, "checkpoints_to_keep": own_session.KEEP_ALL}
        },
        "grid": {"seed": [0]},
        "max_concurrent_trials": 1,
        "pretrain": {
            "experiment": "pretrain_sac_smoke",
            "overrides": {"pretrain": {"dataset": dataset, "epochs": 1, "updates_per_iteration": 5}},
        },
    }
    path = tmp_path / "s3.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.slow
def test_sweep_into_s3_resumes_from_the_bucket_and_reports_from_it(s3, tmp_path):
    env = {**os.environ, **s3, "RAY_ADDRESS": ""}
    cli = [sys.executable, "-m", "rllib_office.cli"]
    data = f"s3://{BUCKET}/data/smoke"
    made = own_session.run([*cli, "dataset", "generate", "smoke", "--out", data, "--num-cpus", "2"], env, timeout=300)
    assert made.returncode == 0, made.stderr[-3000:]
    assert "metadata.json" in _keys(data) and f"wrote {data}" in made.stdout

    out = f"s3://{BUCKET}/sweeps/s3"
    cmd = [*cli, "sweep", str(_sweep_yaml(tmp_path, data)), "--out", out, "--num-cpus", "2"]
    first = own_session.start(cmd, env, stdout=open(tmp_path / "first.log", "w"), stderr=own_session.subprocess.STDOUT)
    # Ctrl-C once a trial has its third checkpoint in the bucket, not its first: Tune uploads a
    # checkpoint before its driver registers it in the experiment state a resume reads, and a
    # Ctrl-C in between resumed the trial from day 0 (seen once in a clean clone).
    try:
        deadline = time.time() + 400
        while first.poll() is None and time.time() < deadline:
            if any("/checkpoint_000002/" in k for k in _keys(out)):  # whichever trial Tune started first
                break
            time.sleep(0.5)
        assert first.poll() is None, (tmp_path / "first.log").read_text()[-3000:]
        os.kill(first.pid, signal.SIGINT)  # what Ctrl-C sends the command (its own process)
        first.wait(timeout=300)
    finally:
        own_session.kill(first)
    log = (tmp_path / "first.log").read_text()
    assert first.returncode == 1 and "--resume" in log, log[-3000:]
    assert "sweep.json" in _keys(out) and "pretrain/summary.json" in _keys(out)  # pushed on the way out

    import shutil

    shutil.rmtree(s3[STAGE_ENV])  # nothing on this machine: the resume reads the bucket alone
    second = own_session.run([*cmd, "--resume"], env, timeout=600)
    assert second.returncode == 0, second.stderr[-3000:]
    trials = json.loads(local_copy(f"{out}/trials.json").read_text())
    assert [t["status"] for t in trials] == ["finished", "finished"]
    for t in trials:
        table = pd.read_parquet(local_copy(f"{out}/{t['trial']}/days.parquet"))
        assert table["day"].tolist() == list(range(DAYS))  # no gap, no day twice
        summary = json.loads(local_copy(f"{out}/{t['trial']}/summary.json").read_text())
        assert summary["checkpoint"].startswith(f"{out}/{t['trial']}/checkpoint_")
    # Tune's state in the bucket: the interrupted trial was restored from its checkpoint. (Its
    # progress.csv there is not evidence: Tune 2.60 leaves a restored trial's session-1 copy.)
    mirror = location(out)
    mirror.pull()
    saved = own_session.saved_trials(mirror.local)
    assert [t["status"] for t in saved] == ["TERMINATED", "TERMINATED"]
    assert all(t["iteration"] == DAYS // 10 for t in saved), saved
    # Exactly one trial restored from its checkpoint in the bucket: the one the Ctrl-C interrupted
    # (Tune may start either first; the other finished before it or started after the resume).
    assert sorted(t["since_restore"] < t["iteration"] for t in saved) == [False, True], saved

    shutil.rmtree(s3[STAGE_ENV])
    report = own_session.run([*cli, "report", out], env, timeout=300)
    assert report.returncode == 0, report.stderr[-3000:]
    assert {"report/results.md", "report/results.json", "report/cost_vs_real_days.png"} <= set(_keys(out))
    assert "Offline-Online SAC" in local_copy(f"{out}/report/results.md").read_text()


def test_two_trials_copying_one_checkpoint_at_once_both_get_it_whole(s3):
    """Two trials on one node may fetch the same pretraining checkpoint together: each copies into
    a temporary name, the first rename wins, the other finds the copy there."""
    from concurrent.futures import ThreadPoolExecutor

    loc = location(f"s3://{BUCKET}/pre/checkpoint_000003")
    for i in range(20):
        (loc.local / "part" / f"{i}.bin").parent.mkdir(parents=True, exist_ok=True)
        (loc.local / "part" / f"{i}.bin").write_bytes(bytes([i]) * 1000)
    loc.push(skip=())
    import shutil

    shutil.rmtree(loc.local)
    with ThreadPoolExecutor(4) as pool:
        copies = list(pool.map(lambda _: local_copy(loc.uri), range(4)))
    assert copies == [loc.local] * 4
    assert sorted(p.name for p in (loc.local / "part").iterdir()) == sorted(f"{i}.bin" for i in range(20))
    assert all((loc.local / "part" / f"{i}.bin").read_bytes() == bytes([i]) * 1000 for i in range(20))
    assert not [p for p in loc.local.parent.iterdir() if p.name.startswith(".")]  # no temporary copy left


def test_checking_a_run_in_the_bucket_copies_no_checkpoint(s3):
    """Validating an init_from or a sweep's pretraining names the checkpoint where it is; only a
    trial that loads it copies it to its node (final_checkpoint)."""
    import shutil

    from rllib_office.errors import ConfigError
    from rllib_office.orchestration.training.resolve import SUMMARY, final_checkpoint, final_checkpoint_ref

    run = location(f"s3://{BUCKET}/pre")
    ckpt = f"{run.uri}/checkpoint_000002"
    (run.local / "checkpoint_000002").mkdir(parents=True)
    (run.local / "checkpoint_000002" / "rllib_checkpoint.json").write_text("{}")
    (run.local / "checkpoint_000002" / "state.pkl").write_bytes(b"weights" * 1000)
    (run.local / SUMMARY).write_text(json.dumps({"checkpoint": ckpt}))
    run.push(skip=())
    shutil.rmtree(run.local)
    assert final_checkpoint_ref(run.uri) == ckpt
    assert final_checkpoint_ref(ckpt) == ckpt
    assert not (run.local / "checkpoint_000002").exists()  # checked in the bucket, not copied
    assert (final_checkpoint(run.uri) / "state.pkl").read_bytes() == b"weights" * 1000
    with pytest.raises(ConfigError, match="no summary.json"):
        final_checkpoint_ref(f"s3://{BUCKET}/nothing")
