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
