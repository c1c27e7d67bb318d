"""The runs behind the docs' tables are kept under docs/results/NAME (day tables, summaries, no
checkpoints): `rllib-office report docs/results/NAME` must give the committed report exactly, and
the docs must quote its table as it is."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from rllib_office.orchestration.report.build import build_report

ROOT = Path(__file__).resolve().parents[1]
KEPT = sorted(p for p in (ROOT / "docs" / "results").iterdir() if (p / "sweep.json").exists())
DOCS = "\n".join(p.read_text() for p in [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))])


def _table_rows(md: str) -> list[str]:
    """The controllers' rows of results.md's tables (baseline rows too)."""
    return [line for line in md.splitlines() if line.startswith("| ") and not line.startswith("| controller")]


def test_results_are_kept():
    assert KEPT, "docs/results/ keeps no run"


@pytest.mark.slow
@pytest.mark.parametrize("kept", KEPT, ids=[p.name for p in KEPT])
def test_the_kept_tables_regenerate_the_committed_report(kept, tmp_path):
    copy = tmp_path / kept.name
    shutil.copytree(kept, copy, ignore=shutil.ignore_patterns("report"))
    regenerated = (build_report(copy) / "results.md").read_text()
    assert regenerated == (kept / "report" / "results.md").read_text()


@pytest.mark.parametrize("kept", KEPT, ids=[p.name for p in KEPT])
def test_the_docs_quote_the_committed_table_as_it_is(kept):
    rows = _table_rows((kept / "report" / "results.md").read_text())
    assert rows
    missing = [row for row in rows if row not in DOCS]
    assert not missing, f"docs/ and README.md do not quote these rows of {kept.name}'s report: {missing}"


def test_the_learning_benchmark_table_is_the_kept_runs_first_2000_days():
    """docs/results.md's learning benchmark is scripts/learning_table.py over the kept runs, cut
    at 2,000 real days: every row of the group table it prints is quoted there as it is."""
    import runpy

    script = runpy.run_path(str(ROOT / "scripts" / "learning_table.py"))
    kept = [ROOT / "docs" / "results" / name for name in ("paper_figure", "two_stage")]
    trials, skipped = script["load_trials"](kept, 2000)
    assert skipped == 5 and len(trials) == 4 * 5 + 5  # two_stage's Online SAC repeats paper_figure's
    assert all(len(t.days) == 2000 for t in trials)
    _, groups = script["tables"](trials, 2000)
    rows = script["markdown"](groups, index=True)[2:]
    results = (ROOT / "docs" / "results.md").read_text()
    missing = [row for row in rows if row not in results]
    assert not missing, f"docs/results.md does not quote these learning-benchmark rows: {missing}"
