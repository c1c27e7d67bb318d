"""The cluster: a real two-node Ray on 127.0.0.1 running a smoke sweep submitted as a job, and the
docker compose file as docker-compose reads it.

The two nodes get their own temp dir, token and free ports, and are stopped by killing exactly
the processes that belong to them (`ray stop` would stop every Ray on the machine, other
people's runs included).
"""

from __future__ import annotations

import json
import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
BIN = Path(sys.executable).parent
LOOPBACK = "127.0.0.1"


def _free_ports(n: int) -> list[int]:
    socks = [socket.socket() for _ in range(n)]
    for s in socks:
        s.bind((LOOPBACK, 0))
    ports = [s.getsockname()[1] for s in socks]
    for s in socks:
        s.close()
    return ports


def _pids_of(marker: str) -> set[int]:
    """Processes whose command line names `marker` (the cluster's temp dir), and their children."""
    parents: dict[int, int] = {}
    mine = set()
    for proc in Path("/proc").iterdir():
        if not proc.name.isdigit():
            continue
        try:
            cmdline = (proc / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            parents[int(proc.name)] = int((proc / "stat").read_text().rsplit(")", 1)[1].split()[1])
        except (OSError, IndexError, ValueError):
            continue
        if marker in cmdline:
            mine.add(int(proc.name))
    grown = True
    while grown:
        children = {p for p, pp in parents.items() if pp in mine and p not in mine}
        mine |= children
        grown = bool(children)
    return mine - {os.getpid()}


def _stop(marker: str) -> None:
    for sig, wait in ((signal.SIGTERM, 5.0), (signal.SIGKILL, 5.0)):
        for pid in _pids_of(marker):
            try:
                os.kill(pid, sig)
            except ProcessLookupError:
                pass
        deadline = time.time() + wait
        while _pids_of(marker) and time.time() < deadline:
            time.sleep(0.2)


def _node_ports(ports: list[int]) -> list[str]:
    names = ["--dashboard-agent-listen-port", "--dashboard-agent-grpc-port", "--metrics-export-port",
             "--runtime-env-agent-port", "--node-manager-port", "--object-manager-port"]  # fmt: skip
    return [f"{n}={p}" for n, p in zip(names, ports, strict=True)]


@pytest.fixture
def two_nodes():
    """A head and a worker of 1 CPU each on 127.0.0.1, token auth on; yields (env, dashboard, temp root)."""
    root = Path(tempfile.mkdtemp(prefix="rlo-cluster-", dir="/tmp"))
    token = root / "auth_token"
    token.write_text(secrets.token_hex(32))
    env = {
        **os.environ,
        "RAY_AUTH_MODE": "token",
        "RAY_AUTH_TOKEN_PATH": str(token),
        "RAY_ADDRESS": "",
        "RAY_USAGE_STATS_ENABLED": "0",
        "PATH": f"{BIN}:{os.environ['PATH']}",
    }
    gcs, dash, client, *ports = _free_ports(15)
    # A temp dir per node: on one machine, nodes sharing one would share (and delete) each other's job files.
    head_temp, worker_temp = ["--temp-dir", str(root / "head")], ["--temp-dir", str(root / "worker")]
    head = [
        str(BIN / "ray"),
        "start",
        "--head",
        "--node-ip-address",
        LOOPBACK,
        "--dashboard-host",
        LOOPBACK,
        "--port",
        str(gcs),
        "--dashboard-port",
        str(dash),
        "--ray-client-server-port",
        str(client),
        "--num-cpus",
        "1",
        "--include-dashboard",
        "true",
        "--disable-usage-stats",
        *head_temp,
        *_node_ports(ports[:6]),
    ]
    worker = [str(BIN / "ray"), "start", "--address", f"{LOOPBACK}:{gcs}", "--node-ip-address", LOOPBACK,
              "--num-cpus", "1", "--disable-usage-stats", *worker_temp, *_node_ports(ports[6:12])]  # fmt: skip
    try:
        for cmd, temp in ((head, "head"), (worker, "worker")):
            for attempt in range(3):
                r = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=120)
                # On a loaded machine a node may miss Ray's fixed 30 s to register with the GCS
                # (ray/_private/node.py): what the failed start left is stopped and it starts again.
                if r.returncode == 0 or "timed out during startup" not in r.stderr or attempt == 2:
                    break
                _stop(str(root / temp))
            assert r.returncode == 0, r.stdout[-2000:] + r.stderr[-2000:]
        yield env, dash, root
    finally:
        _stop(str(root))
        assert not _pids_of(str(root)), "processes of the test's cluster are still running"
        shutil.rmtree(root, ignore_errors=True)


@pytest.mark.slow
def test_smoke_sweep_submitted_as_a_job_runs_on_both_nodes_then_both_stop(ray_session, two_nodes):
    env, dash, root = two_nodes
    sweep = root / "sweep.yaml"
    sweep.write_text(
        yaml.safe_dump(
            {
                "name": "cluster_smoke",
                "experiments": ["online_sac_smoke"],
                "overrides": {"online": {"real_days": 60, "learning_starts_days": 20, "eval_every_days": 30}},
                "grid": {"seed": [0, 1]},
                "max_concurrent_trials": 2,
                "resources_per_trial": {"cpu": 1},
            }
        )
    )
    out = root / "exp"
    address = f"http://{LOOPBACK}:{dash}"
    # Without the cluster's token the job API refuses.
    wrong = root / "wrong_token"
    wrong.write_text(secrets.token_hex(32))
    bad_env = {**env, "RAY_AUTH_TOKEN_PATH": str(wrong)}
    denied = subprocess.run([str(BIN / "ray"), "job", "list", "--address", address],
                            env=bad_env, capture_output=True, text=True, timeout=60)  # fmt: skip
    assert denied.returncode != 0
    cmd = [sys.executable, "-m", "rllib_office.cli", "submit", "--address", address, "--",
           "sweep", str(sweep), "--out", str(out)]  # fmt: skip
    r = subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=400, cwd=ROOT)
    assert r.returncode == 0, r.stdout[-3000:] + r.stderr[-3000:]
    trials = json.loads((out / "trials.json").read_text())
    assert len(trials) == 2 and all(t["status"] == "finished" for t in trials)
    assert len({t["node_id"] for t in trials}) == 2, trials  # one trial on each node
    # One machine: Ray 2.60 advertises the host's routable address for `--node-ip-address 127.0.0.1`
    # (ray/scripts/scripts.py resolves localhost); every address this test gives Ray is loopback.
    assert len({t["node_ip"] for t in trials}) == 1 and all(t["node_ip"] for t in trials)
    for t in trials:
        assert json.loads((out / t["trial"] / "summary.json").read_text())["real_days"] == 60

    # Stopping kills exactly the two nodes: this session's own Ray still answers.
    assert _pids_of(str(root))
    _stop(str(root))
    assert not _pids_of(str(root))
    assert ray_session.get(ray_session.put(41)) == 41 and ray_session.cluster_resources().get("CPU") == 2


def test_submit_carries_the_repository_without_venv_results_or_data():
    from rllib_office.orchestration.cluster.submit import auth_env, runtime_env, submit_command

    env = runtime_env()
    assert Path(env["working_dir"]) == ROOT and {".venv", "results", "offline_data"} <= set(env["excludes"])
    cmd = submit_command(["sweep", "quickstart"], "http://127.0.0.1:8265")
    assert cmd[-5:] == ["python", "-m", "rllib_office.cli", "sweep", "quickstart"]
    assert json.loads(cmd[cmd.index("--runtime-env-json") + 1]) == env
    assert auth_env(None, {"RAY_AUTH_TOKEN": "x"})["RAY_AUTH_MODE"] == "token"
    assert auth_env(None, {"RAY_AUTH_MODE": "disabled", "RAY_AUTH_TOKEN": "x"})["RAY_AUTH_MODE"] == "disabled"


def compose_command() -> list[str] | None:
    """Docker Compose as installed: the v2 plugin (`docker compose`) or the v1 `docker-compose`."""
    if shutil.which("docker"):
        probe = subprocess.run(["docker", "compose", "version"], capture_output=True, text=True, timeout=60)
        if probe.returncode == 0:
            return ["docker", "compose"]
    return ["docker-compose"] if shutil.which("docker-compose") else None


@pytest.mark.skipif(compose_command() is None, reason="neither `docker compose` nor docker-compose is installed")
def test_docker_compose_file_is_valid_with_head_workers_and_submitter():
    r = subprocess.run(
        [*compose_command(), "-f", str(ROOT / "docker" / "docker-compose.yml"), "config"],
        env={**os.environ, "RAY_AUTH_TOKEN": "0" * 64}, capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    services = yaml.safe_load(r.stdout)["services"]
    assert set(services) == {"ray-head", "ray-worker", "submit-paper-figure"}
    assert all(s["shm_size"] and s["environment"]["RAY_AUTH_MODE"] == "token" for s in services.values())
    assert all("healthcheck" in services[n] for n in ("ray-head", "ray-worker"))
    assert all(p.startswith("127.0.0.1:") for p in services["ray-head"]["ports"])  # published on loopback only
    assert "sweep paper_figure" in " ".join(services["submit-paper-figure"]["command"])
    assert "rayproject/ray:2.60.0-py311-cpu" in (ROOT / "docker" / "Dockerfile").read_text()
