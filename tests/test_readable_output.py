"""What a user reads at the end of a command: tables that fit a terminal, a run's scores in
words, and a report of one run folder; read from the runs kept under docs/results/."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from rllib_office.cli import app
from rllib_office.orchestration.report.terminal import TERMINAL_COLUMNS, results_table, run_summary_text

ROOT = Path(__file__).resolve().parents[1]
KEPT = ROOT / "docs" / "results"


def test_the_terminal_table_fits_100_columns_and_drops_columns_no_group_has():
    """future_work: 8 controllers, 2,000 days: no 4,000- or 8,000-day column, every line fits."""
    numbers = json.loads((KEPT / "future_work" / "report" / "results.json").read_text())
    table = results_table(numbers)
    assert max(len(line) for line in table.splitlines()) <= TERMINAL_COLUMNS, table
    assert "4,000" not in table and "8,000" not in table and "$/yr at 1,000 d" in table
    for group in numbers["groups"]:  # every group named in full, even where it needs its own line
        assert any(line == group or line.startswith(group + "  ") for line in table.splitlines()), group
    assert "never" in table  # Online SAC's seeds that never beat TOU are said, not left blank


def test_a_sweep_over_offices_gets_a_table_per_office():
    numbers = json.loads((KEPT / "harder_offices" / "report" / "results.json").read_text())
    table = results_table(numbers)
    assert all(office in table.splitlines() for office in numbers)
    assert max(len(line) for line in table.splitlines()) <= TERMINAL_COLUMNS


def test_train_ends_with_the_runs_scores_in_words():
    (trial,) = (KEPT / "balanced_replay").glob("*offline_fraction=0.3500,seed=0_*")
    summary = json.loads((trial / "summary.json").read_text())
    text = run_summary_text(summary, "results/run")
    assert "{" not in text  # not JSON
    assert f"data cost: {summary['data_cost_days']:,} real days" in text
    assert f"${summary['final_usd_per_year']:,.0f}/yr" in text
    assert "TOU's $28,970" in text and "oracle's $20,493" in text
    assert "tables in results/run" in text and "rllib-office report results/run" in text
    assert max(len(line) for line in text.splitlines()) <= TERMINAL_COLUMNS


@pytest.mark.slow  # the office's exhaustive oracle and three figures
def test_report_reads_one_run_folder(tmp_path):
    """`rllib-office report RUN_DIR` on a finished run (here one kept trial's folder, which has a
    train run's layout): figures, results.md, and a table that fits the terminal."""
    (trial,) = (KEPT / "balanced_replay").glob("*offline_fraction=0.3500,seed=0_*")
    run = tmp_path / "run"
    shutil.copytree(trial, run, ignore=shutil.ignore_patterns("report"))
    result = CliRunner().invoke(app, ["report", str(run)])
    assert result.exit_code == 0, (result.output, result.exception)
    assert {p.name for p in (run / "report").iterdir()} >= {
        "cost_vs_real_days.png",
        "policy_vs_real_days.png",
        "cost_first_1000_days.png",
        "results.md",
        "results.json",
    }
    assert "Offline-Online SAC, online.offline_fraction=0.35" in (run / "report" / "results.md").read_text()
    table = [line for line in result.output.splitlines() if str(run) not in line]  # not the paths' lines
    assert max(len(line) for line in table) <= TERMINAL_COLUMNS, result.output
    assert f"{run}/report/results.md" in result.output
    neither = CliRunner().invoke(app, ["report", str(tmp_path)])
    assert neither.exit_code == 2 and "neither a sweep folder" in neither.stderr


@pytest.mark.slow  # the office's exhaustive oracle and a figure of 10 seeds
def test_the_figures_draw_each_seed_and_its_data_cost_under_one_title(tmp_path, monkeypatch):
    """balanced_replay: 2 groups x 5 seeds. Each seed a thin line, a marker per seed with a data
    cost, the mean bold above TOU's line; the oracle inside the frame; no "X (source: X)"."""
    import matplotlib.pyplot as plt

    from rllib_office.orchestration.report.build import load_trials
    from rllib_office.orchestration.report.plot import plot_groups
    from rllib_office.orchestration.scoring import data_cost_days
    from rllib_office.sim.baselines import all_baselines
    from rllib_office.sim.scenario import load_scenario

    trials, _ = load_trials(KEPT / "balanced_replay")
    scenario = load_scenario("officelearn-2021")
    base = all_baselines(scenario)
    kept = []
    monkeypatch.setattr(plt, "close", kept.append)  # keep the figure to read it
    plot_groups(trials, scenario, base, tmp_path / "c.png", "deployed", "balanced_replay: deployed cost")
    (fig,) = kept
    (ax,) = fig.axes
    thin = [line for line in ax.lines if line.get_linewidth() < 1 and line.get_linestyle() == "-"]
    markers = [line for line in ax.lines if line.get_marker() == "v"]
    with_cost = [t for t in trials if data_cost_days(t.deployed_cost(), t.summary["tou_usd_per_day"], 100) is not None]
    assert len(thin) == len(trials) == 10 and len(markers) == len(with_cost) > 0
    means = [line for line in ax.lines if line.get_linewidth() >= 2]
    tou = [line for line in ax.lines if line.get_label().startswith("TOU")][0]
    assert len(means) == 2 and all(m.get_zorder() > tou.get_zorder() for m in means)
    lo, hi = ax.get_ylim()
    assert lo < base["oracle"].usd_per_year < hi and lo < base["flat"].usd_per_year < hi
    assert "(source: officelearn-2021)" not in ax.get_title() and ax.get_title().count("balanced_replay") == 1
    plt.close("all")
