"""Progress bars that label what they count and stay readable in a log file.

On a terminal a bar redraws in place. When stderr is not a terminal (`main.sh > log`, a Ray job's
log, CI), tqdm's redraws would pile up as carriage returns on one line of the file; there the bar
prints one plain line at most every LOG_INTERVAL_S seconds (and its last state at the end); a
caller that sets a postfix passes `refresh=False`, or each call would print a line.
"""

from __future__ import annotations

import sys
from typing import Any, TextIO

LOG_INTERVAL_S = 30.0  # seconds between two lines of a bar in a log file
LOG_FORMAT = "{desc}: {percentage:3.0f}% {n_fmt}/{total_fmt} [{elapsed}<{remaining}, {rate_fmt}{postfix}]"


class _Lines:
    """A file for tqdm that turns each redraw (`\\r` + bar) into one line of its own."""

    def __init__(self, stream: TextIO) -> None:
        self.stream = stream

    def write(self, text: str) -> None:
        text = text.replace("\r", "").strip()
        if text:
            self.stream.write(text + "\n")

    def flush(self) -> None:
        self.stream.flush()


def progress_bar(total: int, desc: str, unit: str, **kwargs: Any):
    """A tqdm bar labelled `desc` (what it counts: `pretraining`, `sweep quickstart`, ...)."""
    from tqdm import tqdm

    stream = sys.stderr
    if stream.isatty():
        return tqdm(total=total, desc=desc, unit=unit, dynamic_ncols=True, file=stream, **kwargs)
    kwargs = {"mininterval": LOG_INTERVAL_S, "bar_format": LOG_FORMAT, **kwargs}
    return tqdm(total=total, desc=desc, unit=unit, file=_Lines(stream), **kwargs)
