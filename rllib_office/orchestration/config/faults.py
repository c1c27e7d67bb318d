"""The fault policy's one field, shared by the experiment (`train`) and the sweep config.

`max_failures`: how many times Ray Tune restarts a failed trial from its last checkpoint (a
node lost, an actor killed, a checkpoint upload that failed) before the run counts it errored.
3 by default, as a cluster needs: a preempted worker node costs a trial one restart. 0 makes
every failure final (the trial errors and `--resume` continues it).
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

DEFAULT_MAX_FAILURES = 3
MaxFailures = Annotated[
    int,
    Field(
        ge=0,
        le=100,
        description="restarts of a failed trial from its last checkpoint (Tune's FailureConfig); 0: none",
    ),
]
