"""`rllib-office export`: the kept tables of a sweep, and `--add` for the seeds another sweep
ran. Built from the kept two_stage sweep (docs/results/two_stage), split in two by seed."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import pytest

from rllib_office.errors import ConfigError
from rllib_office.orchestration.report.build import build_report
from rllib_office.orchestration.report.export import ADDED_FILE, add_tables, export_tables

KEPT = Path(__file__).resolve().parents[1] / "docs" / "results" / "two_stage"


def _part(tmp_path: Path, name: str, seeds: set[int]) -> Path:
    """A sweep folder holding the kept sweep's trials of `seeds` only (as a sweep of those seeds)."""
    out = tmp_path / name
    out.mkdir()
    shutil.copyfile(KEPT / "sweep.json", out / "sweep.json")
    index = [t for t in json.loads((KEPT / "trials.json").read_text()) if t["seed"] in seeds]
    (out / "trials.json").write_text(json.dumps(index))
    for t in index:
        shutil.copytree(KEPT / t["trial"], out / t["trial"])
    return out


def test_a_sweep_added_to_its_first_part_gives_the_whole_sweeps_report(tmp_path):
    first, later = _part(tmp_path, "first", {0, 1, 2}), _part(tmp_path, "later", {3, 4})
    dest = tmp_path / "kept"
    assert len(export_tables(first, dest)) == 6
    assert len(add_tables(later, dest)) == 4
    whole = (KEPT / "report" / "results.md").read_text()
    assert (build_report(dest) / "results.md").read_text() == whole
    assert len(json.loads((dest / "trials.json").read_text())) == 10
    assert [s["resolved"]["sweep"]["name"] for s in json.loads((dest / ADDED_FILE).read_text())] == ["two_stage"]


def test_adding_a_seed_twice_or_another_sweep_is_one_line(tmp_path):
    first, later = _part(tmp_path, "first", {0, 1}), _part(tmp_path, "later", {1, 2})
    dest = tmp_path / "kept"
    with pytest.raises(ConfigError, match="keeps no sweep yet"):
        add_tables(first, dest)
    export_tables(first, dest)
    with pytest.raises(ConfigError, match=r"already keeps '2-Stage DAgger SAC' seed 1 \(2 such\)"):
        add_tables(later, dest)
    data = json.loads((later / "sweep.json").read_text())
    data["resolved"]["sweep"]["name"] = "paper_figure"
    (later / "sweep.json").write_text(json.dumps(data))
    with pytest.raises(ConfigError, match="only trials of the same sweep"):
        add_tables(later, dest)
    assert len(json.loads((dest / "trials.json").read_text())) == 4  # nothing was added
