"""A killed run's result files: a torn last line is read past, and cut off before a resume appends."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from rllib_office.orchestration.training.tune_files import read_results, repair_torn_lines


def _record(i: int) -> str:
    """A result line as Tune writes it, big enough (about 16 KiB) to reach the file in pieces."""
    return json.dumps({"training_iteration": i, "done": False, "info": {"learner": {"x": list(range(3000))}}})


def _torn(i: int, keep: int = 8192) -> str:
    """The first `keep` characters of record i: what a SIGKILL between two buffer flushes leaves."""
    line = _record(i)
    assert len(line) > keep
    return line[:keep]


def test_a_torn_last_line_is_left_out(tmp_path):
    path = tmp_path / "result.json"
    path.write_text(_record(1) + "\n" + _record(2) + "\n" + _torn(3))  # killed while writing iteration 3
    assert [r["training_iteration"] for r in read_results(path)] == [1, 2]


def test_a_record_glued_to_a_torn_line_is_recovered(tmp_path):
    """Without the repair, the resumed session appends its first record to the torn line."""
    path = tmp_path / "result.json"
    path.write_text(_record(1) + "\n" + _torn(2, 16369) + _record(2) + "\n" + _record(3) + "\n")
    with pytest.raises(json.JSONDecodeError, match="line 1 column"):  # a plain reader fails, as in the flake
        [json.loads(line) for line in path.read_text().splitlines()]
    assert [r["training_iteration"] for r in read_results(path)] == [1, 2, 3]


def test_repair_cuts_the_torn_line_so_the_resumed_session_appends_whole_lines(tmp_path):
    trial = tmp_path / "tune" / "exp" / "trial_0"
    trial.mkdir(parents=True)
    result, progress = trial / "result.json", trial / "progress.csv"
    result.write_text(_record(1) + "\n" + _torn(2))
    progress.write_text("training_iteration,done\n1,False\n2,Fa")
    whole = trial / "other" / "result.json"  # an intact file is left as it is
    whole.parent.mkdir()
    whole.write_text(_record(1) + "\n")
    assert sorted(repair_torn_lines(tmp_path)) == sorted([result, progress])
    with result.open("a") as f:  # as Tune's JSON logger appends on restore
        f.write(_record(2) + "\n")
    assert [json.loads(line)["training_iteration"] for line in result.read_text().splitlines()] == [1, 2]
    assert progress.read_text() == "training_iteration,done\n1,False\n"
    assert whole.read_text() == _record(1) + "\n" and repair_torn_lines(tmp_path) == []


def test_a_file_of_one_torn_line_is_emptied_and_missing_files_read_empty(tmp_path):
    path = tmp_path / "result.json"
    path.write_text(_torn(1))
    assert read_results(path) == []
    repair_torn_lines(tmp_path)
    assert path.read_bytes() == b""
    assert read_results(Path(tmp_path / "none.json")) == []
