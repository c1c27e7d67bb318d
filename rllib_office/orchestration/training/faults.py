"""The fault policy of `train` and `sweep`, and what a trial says of its own restores.

A trial that fails (its node died, its actor crashed, a checkpoint upload failed) is restarted
by Ray Tune from its last checkpoint in the run's storage, on whichever node has room, up to
`max_failures` times (the experiment's field for `train`, the sweep's for a sweep; Tune's
`FailureConfig`). A resumed run keeps the policy of its first start (Tune's saved run config).

The trial itself records each restore (`ExperimentTrial.restore`): the checkpoint it loaded,
that checkpoint's iteration and the node the checkpoint was written on, reported with every
result after it beside the node it runs on now. So the report reads a restore from Tune's own
results (the last one a trial reported), never from guesses at file times.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from rllib_office.storage import base_name

RESTORED_FROM = "restored_from"  # the checkpoint folder a trial last restored from ("" if none)
RESTORED_ITERATION = "restored_iteration"  # that checkpoint's training iteration
RESTORED_FROM_NODE = "restored_from_node"  # the node that wrote it (where the trial ran before)
RESTORE = "restore"  # in trials.json and summary.json: the record below, or null


def restore_metrics(checkpoint_path: str, checkpoint_metrics: dict[str, Any], node_key: str) -> dict[str, Any]:
    """What a trial reports after restoring from a checkpoint (Tune hands the result the
    checkpoint was saved with: its iteration and the node it ran on)."""
    return {
        RESTORED_FROM: base_name(checkpoint_path),
        RESTORED_ITERATION: int(checkpoint_metrics.get("training_iteration", 0)),
        RESTORED_FROM_NODE: checkpoint_metrics.get(node_key) or "",
    }


def not_restored() -> dict[str, Any]:
    """The same keys for a trial that started from scratch (Tune's loggers want fixed columns)."""
    return {RESTORED_FROM: "", RESTORED_ITERATION: 0, RESTORED_FROM_NODE: ""}


def restore_record(metrics: dict[str, Any] | None, node_key: str) -> dict[str, Any] | None:
    """From a trial's last result: the checkpoint it was last restored from, that checkpoint's
    iteration, the node that wrote it and the node that finished it; None when it ran through."""
    if not metrics or not metrics.get(RESTORED_FROM):
        return None
    return {
        "checkpoint": metrics[RESTORED_FROM],
        "iteration": int(metrics.get(RESTORED_ITERATION, 0)),
        "from_node": metrics.get(RESTORED_FROM_NODE) or None,
        "node": metrics.get(node_key),
    }


def restore_line(trial: str, record: dict[str, Any]) -> str:
    """One line of output for a restored trial."""
    where = record["node"] or "?"
    before = f" (written on node {record['from_node']})" if record["from_node"] else ""
    moved = "" if record["from_node"] in (None, record["node"]) else ", another node"
    return (
        f"{trial}: restored from {record['checkpoint']}{before} at iteration {record['iteration']}, "
        f"finished on node {where}{moved}"
    )


def failure_config(max_failures: int):
    """Tune's FailureConfig for the policy."""
    from ray import tune

    return tune.FailureConfig(max_failures=max_failures)


def written_files(folder: str | Path) -> dict[str, int]:
    """Every file of a checkpoint as the trial wrote it: relative path -> size."""
    root = Path(folder)
    return {p.relative_to(root).as_posix(): p.stat().st_size for p in root.rglob("*") if p.is_file()}


def check_stored(fs: Any, path: str, written: dict[str, int]) -> None:
    """Raise OSError unless the storage (a pyarrow filesystem) holds every written file of the
    checkpoint at `path`, at its size."""
    import pyarrow.fs as pafs

    root = path.rstrip("/")
    infos = fs.get_file_info(pafs.FileSelector(root, recursive=True, allow_not_found=True))
    stored = {i.path[len(root) :].lstrip("/"): i.size for i in infos if i.type == pafs.FileType.File}
    missing = sorted(k for k, size in written.items() if stored.get(k) != size)
    if missing:
        raise OSError(
            f"checkpoint {path}: {len(missing)} of {len(written)} files did not reach the storage ({missing[:3]})"
        )
