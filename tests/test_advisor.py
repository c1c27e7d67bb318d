"""The daily advisor (docs/deploy.md): its days are the protocol's, a bad log changes nothing,
an interrupted run leaves the state whole."""

from __future__ import annotations

import signal
from pathlib import Path

import numpy as np
import own_session
import pandas as pd
import pytest
from typer.testing import CliRunner

from rllib_office.cli import app
from rllib_office.control.meter_export import SimulatedMeter
from rllib_office.control.meter_log import KWH, POINTS, PRICES, MeterDays, read_day_log, write_day_log
from rllib_office.orchestration.advisor.advise import Advisor, run_advice
from rllib_office.orchestration.advisor.rehearse import rehearse
from rllib_office.orchestration.advisor.state import init_state
from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.orchestration.training.controllers import build_controller
from rllib_office.orchestration.training.resolve import resolve

# officelearn-2021's published workers can use less than nothing in an hour (fixed part -0.1), which
# no meter logs: the advisor's offices here are the paper's (every hour's demand positive).
OFFICE = "paper"


def _protocol_days(exp, days: int) -> pd.DataFrame:
    """The protocol's run: the registry's controller, `train()` until `days` real days."""
    loop = build_controller(resolve(exp))
    while len(loop.day_log) < days:
        loop.train()
    return loop.day_log.frame()


def _assert_same_days(protocol: pd.DataFrame, advisor: pd.DataFrame) -> None:
    assert len(advisor) == len(protocol)
    assert (np.stack(advisor["points"]) == np.stack(protocol["points"])).all()
    pd.testing.assert_frame_equal(advisor.drop(columns="points"), protocol.drop(columns="points"), check_exact=True)


@pytest.mark.slow
def test_advisor_days_are_the_protocols_for_200_days(tmp_path: Path) -> None:
    """The goal: a simulated office exports its meter log day by day, the advisor reads it and
    advises the next day; its 200 days are the protocol run's of the same controller and seed,
    points, bills and rewards exactly (the search told every bill, in the same order)."""
    exp = load_experiment("cmaes", {"scenario": OFFICE, "blackbox": {"real_days": 200}})
    protocol = _protocol_days(exp, 200)
    init_state(tmp_path / "state", exp)
    rehearse(tmp_path / "state", 200, tmp_path / "day_log.csv", progress=False)
    _assert_same_days(protocol, Advisor(tmp_path / "state").loop.day_log.frame())


@pytest.mark.slow
def test_model_predictive_advisor_refits_as_the_protocol(tmp_path: Path) -> None:
    """The model-predictive planner through the advisor: its ensemble's fits (days 10 and 20)
    and plans on the logged days are the protocol's, day for day."""
    small = {"real_days": 30, "eval_every_days": 1000, "first_fit_days": 10, "refit_every_days": 10}
    exp = load_experiment("model_predictive_smoke", {"scenario": OFFICE, "model_predictive": small})
    protocol = _protocol_days(exp, 30)
    init_state(tmp_path / "state", exp)
    advice = rehearse(tmp_path / "state", 30, tmp_path / "day_log.parquet", progress=False)
    _assert_same_days(protocol, Advisor(tmp_path / "state").loop.day_log.frame())
    assert advice.bill is not None and advice.bill.source.startswith("ensemble")
    assert advice.bill.low <= advice.bill.mean <= advice.bill.high


def _state_with_days(
    tmp_path: Path, days: int, scenario: str = OFFICE, kind: str = "random_search"
) -> tuple[Path, Path, MeterDays]:
    """A state folder with `days` accepted days of a black-box advisor (random search), and their log."""
    exp = load_experiment(kind, {"scenario": scenario})
    folder, log = tmp_path / "state", tmp_path / "day_log.csv"
    init_state(folder, exp)
    meter = SimulatedMeter({"scenario": scenario}, exp.seed)
    logged = meter.deploy(np.full(10, 5.0))
    for _ in range(days - 1):
        logged = logged.plus(meter.deploy(np.full(10, 5.0)))
    write_day_log(logged, log)
    run_advice(folder, log, None)
    return folder, log, logged


def _snapshot(folder: Path) -> dict[str, bytes]:
    return {p.name: p.read_bytes() for p in sorted(folder.iterdir())}


def _break(frame: pd.DataFrame, row: int, column: str, value: object) -> pd.DataFrame:
    bad = frame.astype(object).copy()
    bad.loc[row, column] = value
    return bad


# (name, how the log is broken, the row and the column the error names, what it says). Rows 1-3
# are the accepted days, 4-8 the new ones: each break but the last is in a new day.
BAD_LOGS = [
    ("missing hour", lambda f: _break(f, 3, KWH[4], ""), 4, KWH[4], "missing hour"),
    ("missing hour column", lambda f: f.drop(columns=KWH[9]), None, KWH[9], "missing"),
    ("negative kWh", lambda f: _break(f, 4, KWH[2], -3.5), 5, KWH[2], "negative"),
    ("non-numeric kWh", lambda f: _break(f, 5, KWH[0], "12,5"), 6, KWH[0], "not a number"),
    ("duplicated date", lambda f: _break(f, 5, "date", f.loc[4, "date"]), 6, "date", "repeats row 5"),
    ("out-of-order date", lambda f: _break(f, 5, "date", "2024-12-31"), 6, "date", "comes before row 5"),
    ("points above 10", lambda f: _break(f, 6, POINTS[7], 10.5), 7, POINTS[7], "outside [0, 10]"),
    ("negative points", lambda f: _break(f, 6, POINTS[0], -0.1), 7, POINTS[0], "outside [0, 10]"),
    ("an accepted day changed", lambda f: _break(f, 0, KWH[5], float(f.loc[0, KWH[5]]) + 1), 1, KWH[5], "as accepted"),
    ("a column named twice", lambda f: f.rename(columns={KWH[1]: KWH[0]}), None, KWH[0], "named twice"),
]


@pytest.mark.parametrize("name,breaks,row,column,says", BAD_LOGS, ids=[b[0] for b in BAD_LOGS])
def test_bad_log_is_refused_in_one_line_and_changes_nothing(tmp_path: Path, name, breaks, row, column, says) -> None:
    """Each bad log: exit 2, one line naming the file, row and column; the state byte for byte as it was."""
    folder, log, logged = _state_with_days(tmp_path, 3)
    meter = SimulatedMeter({"scenario": OFFICE}, 0)
    more = meter.deploy(np.full(10, 5.0))
    for _ in range(7):
        more = more.plus(meter.deploy(np.full(10, 5.0)))
    frame = logged.plus(more.rows(3)).frame()  # the 3 accepted days, then 5 new ones
    bad = tmp_path / "bad_log.csv"
    breaks(frame).to_csv(bad, index=False)
    before = _snapshot(folder)
    result = CliRunner().invoke(app, ["advise", str(folder), "--log", str(bad)])
    assert result.exit_code == 2, result.output
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1, lines
    assert str(bad) in lines[0] and f"column {column}" in lines[0] and says in lines[0], lines[0]
    if row is not None:
        assert f"row {row}," in lines[0]
    assert _snapshot(folder) == before
    ok = tmp_path / "good_log.csv"
    frame.to_csv(ok, index=False)
    assert CliRunner().invoke(app, ["advise", str(folder), "--log", str(ok)]).exit_code == 0  # the unbroken log passes


def test_rtp_office_log_without_prices_is_refused(tmp_path: Path) -> None:
    """An office whose tariff changes by day: a log without a day's prices, or prices none of
    its profiles, is refused in one line; the state is unchanged."""
    exp = load_experiment("random_search", {"scenario": "officelearn-2021-rtp"})
    folder = tmp_path / "state"
    init_state(folder, exp)
    meter = SimulatedMeter({"scenario": "officelearn-2021-rtp"}, 0)
    days = meter.deploy(np.full(10, 5.0)).plus(meter.deploy(np.full(10, 5.0)))
    days = MeterDays(days.dates, days.points, np.abs(days.kwh), days.prices)  # the 2021 workers' kWh can be < 0
    before = _snapshot(folder)
    frame = days.frame()
    cases = {
        "no_prices": (frame.drop(columns=list(PRICES)), f"column {PRICES[0]}: missing: office"),
        "no_column": (frame.drop(columns=PRICES[3]), f"column {PRICES[3]}"),
        "empty_cell": (_break(frame, 1, PRICES[6], ""), f"row 2, column {PRICES[6]}"),
        "not_a_profile": (_break(frame, 0, PRICES[0], 0.5), "row 1, column price_08..price_17"),
    }
    tomorrow = ",".join(map(repr, meter.tomorrow_prices().tolist()))
    for name, (bad, where) in cases.items():
        path = tmp_path / f"{name}.csv"
        bad.to_csv(path, index=False)
        result = CliRunner().invoke(app, ["advise", str(folder), "--log", str(path), "--prices", tomorrow])
        assert result.exit_code == 2, (name, result.output)
        assert len(result.stderr.strip().splitlines()) == 1 and where in result.stderr, (name, result.stderr)
        assert _snapshot(folder) == before, name
    result = CliRunner().invoke(app, ["advise", str(folder), "--log", str(tmp_path / "no_column.csv")])
    assert result.exit_code == 2 and "--prices" in result.stderr  # tomorrow's prices are needed too


def test_log_in_csv_or_parquet_reads_the_same_days(tmp_path: Path) -> None:
    """The same days written as CSV and as Parquet read back exactly (floats and dates)."""
    _, log, logged = _state_with_days(tmp_path, 4)
    write_day_log(logged, tmp_path / "log.parquet")
    scenario = load_experiment("random_search", {"scenario": OFFICE}).office
    for path in (log, tmp_path / "log.parquet"):
        got = read_day_log(path, scenario)
        assert got.dates == logged.dates
        assert (got.points == logged.points).all() and (got.kwh == logged.kwh).all()
        assert (got.prices == logged.prices).all()


def test_interrupted_advice_leaves_the_state_as_it_was(tmp_path: Path) -> None:
    """A Ctrl-C while a long log is read and replayed (SIGINT from a timer, mid-run: 600 new
    days take seconds, the timer 0.3 s) leaves the state byte for byte as it was, and usable."""
    folder, log, logged = _state_with_days(tmp_path, 2)
    meter = SimulatedMeter({"scenario": OFFICE}, 0)
    rng = np.random.default_rng(0)
    long = meter.deploy(logged.points[0]).plus(meter.deploy(logged.points[1]))
    for _ in range(600):
        long = long.plus(meter.deploy(rng.uniform(0, 10, 10)))
    write_day_log(long, log)
    before = _snapshot(folder)
    previous = signal.signal(signal.SIGALRM, signal.default_int_handler)
    signal.setitimer(signal.ITIMER_REAL, 0.3)
    try:
        with pytest.raises(KeyboardInterrupt):
            run_advice(folder, log, None)
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, previous)
    assert _snapshot(folder) == before
    assert Advisor(folder).days.dates == logged.dates


def test_state_folder_is_never_overwritten(tmp_path: Path) -> None:
    """advise-init where a state exists is refused (its accepted days would be lost)."""
    folder, _, _ = _state_with_days(tmp_path, 2)
    before = _snapshot(folder)
    result = CliRunner().invoke(app, ["advise-init", str(folder), "-e", "random_search", "--set", f"scenario={OFFICE}"])
    assert result.exit_code == 2 and "already an advisor state folder" in result.stderr
    assert _snapshot(folder) == before


def test_the_documented_example_log_is_accepted(tmp_path: Path) -> None:
    """docs/examples/day_log.csv (docs/deploy.md) is a log the advisor takes: its 5 days accepted."""
    example = Path(__file__).parents[1] / "docs" / "examples" / "day_log.csv"
    folder = tmp_path / "state"
    init_state(folder, load_experiment("cmaes", {"scenario": OFFICE}))
    result = CliRunner().invoke(app, ["advise", str(folder), "--log", str(example), "--json"])
    assert result.exit_code == 0, result.output
    assert '"new_days": 5' in result.stdout and Advisor(folder).days.dates[-1] == "2025-01-10"


@pytest.mark.parametrize("kind", ["random_search", "cmaes"])
def test_advise_command_loads_only_what_its_controller_needs(tmp_path: Path, kind: str) -> None:
    """`rllib-office advise` in a fresh Python, on a random-search or a CMA-ES state: the day's
    command loads no Ray, torch or BoTorch (the controller needs none), no pandas (a CSV log is
    read with `csv`), no scipy.optimize (the oracle's; TOU's points need none) and no scipy.stats
    (the cmaes package's, for variants the suite never runs: rllib_office.cma), which were most of
    its cold start's CPU seconds (docs/deploy.md, "How fast")."""
    folder, log, _ = _state_with_days(tmp_path, 3, kind=kind)
    lines, loaded, _ = own_session.advise_in_fresh_python([folder, "--log", log], timeout=120)
    assert any(line.startswith("tomorrow's points") for line in lines), lines
    found = own_session.loaded_of(loaded, ("ray", "torch", "botorch", "pandas", "scipy.optimize", "scipy.stats"))
    assert not found, found[:10]
    assert "rllib_office.blackbox.search" in loaded  # the controller itself was loaded and ran
