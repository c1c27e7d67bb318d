"""The CLI's simulator commands, run as a user would."""

from __future__ import annotations

import json
import subprocess
import sys


def run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, "-m", "rllib_office.cli", *args], capture_output=True, text=True, timeout=300
    )


def test_baselines_json():
    out = run("baselines", "--scenario", "officelearn-2021", "--json")
    assert out.returncode == 0, out.stderr
    data = json.loads(out.stdout)
    assert set(data) == {"tou", "flat", "oracle"}
    for entry in data.values():
        assert {"usd_per_day", "usd_per_year", "kwh_per_day", "co2_kg_per_year"} <= set(entry)
    assert len(data["oracle"]["points"]) == 10
    assert round(data["tou"]["usd_per_day"], 2) == 75.88


def test_bad_scenario_is_one_line_and_exit_2():
    out = run("baselines", "--scenario", "nope")
    assert out.returncode == 2
    assert out.stderr.strip().count("\n") == 0
    assert "unknown scenario 'nope'" in out.stderr
    assert "Traceback" not in out.stderr


def test_baselines_lists_the_learning_office_first_and_says_why_the_papers_oracle_is_tou():
    from typer.testing import CliRunner

    from rllib_office.cli import app

    out = CliRunner().invoke(app, ["baselines"])  # in this process: its oracles are searched once for all tests
    assert out.exit_code == 0, out.output
    first, second = out.stdout.split("\n\n")[:2]
    assert first.startswith("scenario officelearn-2021") and second.startswith("scenario paper"), out.stdout
    assert "oracle = TOU" not in first  # the learning office's oracle is $41.97/day against TOU's $75.88
    assert "oracle = TOU: curtail_shift workers follow only the points' order" in second
    assert max(len(line) for line in out.stdout.splitlines()) <= 100
