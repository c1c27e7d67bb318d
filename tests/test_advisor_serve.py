"""The advisor's Ray Serve app, a real Serve instance on the session's Ray, asked by a real HTTP
client: a missing or wrong token is refused, the right one gets the command's advice, a day
POSTed is appended as the command appends it, and Serve listens on 127.0.0.1 only."""

from __future__ import annotations

import json
import secrets
import socket
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from rllib_office.control.meter_export import SimulatedMeter
from rllib_office.control.meter_log import KWH
from rllib_office.orchestration.advisor.advise import Advisor, run_advice
from rllib_office.orchestration.advisor.state import init_state
from rllib_office.orchestration.config.experiment import load_experiment


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _ask(url: str, token: str | None, body: object | None = None) -> tuple[int, dict]:
    """One request with urllib (a real HTTP client); (status, JSON answer)."""
    data = None if body is None else json.dumps(body).encode()
    request = urllib.request.Request(url, data=data, method="GET" if body is None else "POST")
    if token is not None:
        request.add_header("Authorization", f"Bearer {token}")
    try:
        with urllib.request.urlopen(request, timeout=60) as answer:
            return answer.status, json.loads(answer.read())
    except urllib.error.HTTPError as err:
        return err.code, json.loads(err.read())


def _listening_addresses(port: int) -> set[str]:
    """The local addresses with a TCP socket listening on `port` (Linux's /proc/net/tcp, tcp6)."""
    found = set()
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        for line in Path(table).read_text().splitlines()[1:]:
            local, state = line.split()[1], line.split()[3]
            address, hex_port = local.rsplit(":", 1)
            if state == "0A" and int(hex_port, 16) == port:
                found.add(address)
    return found


def _other_ipv4_addresses() -> list[str]:
    """This machine's IPv4 addresses other than loopback (/proc/net/fib_trie's local hosts)."""
    lines = Path("/proc/net/fib_trie").read_text().splitlines()
    found = {prev.split()[-1] for prev, line in zip(lines[:-1], lines[1:], strict=True) if "/32 host LOCAL" in line}
    return sorted(ip for ip in found if not ip.startswith("127."))


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


@pytest.mark.slow
def test_serve_needs_the_token_and_listens_on_loopback_only(ray_session, tmp_path: Path) -> None:
    from ray import serve

    from rllib_office.orchestration.advisor.serve import start_advisor

    exp = load_experiment("random_search", {"scenario": "paper"})
    folder = tmp_path / "state"
    init_state(folder, exp)
    token, port = secrets.token_hex(16), _free_port()
    start_advisor(folder, token, port)
    try:
        base = f"http://127.0.0.1:{port}"
        meter = SimulatedMeter({"scenario": "paper"}, exp.seed)
        before = _snapshot(folder)
        for who in (None, "wrong-" + token, token[:-1]):
            assert _ask(f"{base}/advice", who)[0] == 401
            assert _ask(f"{base}/day", who, {"date": "2025-01-06"})[0] == 401
        assert _snapshot(folder) == before  # a refused request changes nothing

        status, advice = _ask(f"{base}/advice", token)
        assert status == 200 and advice["points"] == run_advice(folder, None, None).points

        row = meter.deploy(np.asarray(advice["points"])).frame().iloc[0].to_dict()
        status, advice = _ask(f"{base}/day", token, row)
        assert status == 200 and advice["day"] == 1 and advice["new_days"] == 1
        assert Advisor(folder).days.dates == (row["date"],)

        after = _snapshot(folder)
        bad = {**row, "date": "2025-01-07", KWH[3]: -1.0}
        status, answer = _ask(f"{base}/day", token, bad)
        assert status == 400 and "row 1, column kwh_11" in answer["error"] and "\n" not in answer["error"]
        assert _snapshot(folder) == after

        addresses = _listening_addresses(port)
        assert addresses == {"0100007F"}, addresses  # 127.0.0.1, and no other interface (0.0.0.0, ::)
        for ip in _other_ipv4_addresses():
            with socket.socket() as s, pytest.raises(OSError):
                s.settimeout(5)
                s.connect((ip, port))
    finally:
        serve.shutdown()
