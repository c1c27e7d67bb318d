"""Tune's per-trial result files (result.json, progress.csv) as a killed run leaves them.

Tune appends one line per training iteration: `json.dump(result, f); f.write("\\n"); f.flush()`
on a buffered text file (ray.tune.logger.json). A result of more than the buffer (8 KiB; the
suite's are about 16 KiB) reaches the file in several writes, so a SIGKILL between two of them
leaves a torn last line: a prefix of the record without its newline. A resumed run reopens the
file in append mode, and its first record lands on the torn line's end (`JSONDecodeError:
Expecting ',' delimiter: line 1 column 16369`). Two defences, used together:

- `repair_torn_lines` cuts a torn last line off before Tune resumes (`train` and `sweep --resume`);
- `read_results` skips a torn last line and recovers a whole record glued to a torn one, so a
  file written before the repair existed, or read while its run was killed, still reads.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

RESULT_FILE, PROGRESS_FILE = "result.json", "progress.csv"


def read_results(path: Path) -> list[dict[str, Any]]:
    """Tune's results in a result.json, one per iteration, in order; torn records left out."""
    path = Path(path)
    if not path.exists():
        return []
    rows = []
    for line in path.read_text().splitlines():
        if line.strip():
            row = _whole_record(line)
            if row is not None:
                rows.append(row)
    return rows


def _whole_record(line: str) -> dict[str, Any] | None:
    """The line's record; for a torn prefix with a whole record after it, that record; None for
    a torn line alone (a whole record starts with `{"` and runs to the end of the line)."""
    try:
        return json.loads(line)
    except json.JSONDecodeError:
        pass
    start = line.find('{"', 1)
    while start != -1:
        try:
            return json.loads(line[start:])
        except json.JSONDecodeError:
            start = line.find('{"', start + 1)
    return None


def repair_torn_lines(folder: Path) -> list[Path]:
    """Cut the torn last line (bytes after the last newline) off every result.json and
    progress.csv under `folder`; returns the files repaired. Call it before Tune appends."""
    repaired = []
    for name in (RESULT_FILE, PROGRESS_FILE):
        for path in Path(folder).rglob(name):
            data = path.read_bytes()
            if data and not data.endswith(b"\n"):
                keep = data.rfind(b"\n") + 1  # 0 when the only line is torn: an empty file
                with path.open("r+b") as f:
                    f.truncate(keep)
                repaired.append(path)
    return repaired
