"""metadata.json: everything needed to trust, reproduce and read a dataset (Minari's spirit).

It holds the dataset's id and version, the observation and action spaces, the source scenario's
full config and every variant's overrides of it (together: the config of every environment
variant), the behaviour policy, the seed and how each random stream derives from it, counts per
response type, the schema version, the package version and git commit, the creation time, a
sha256 per file, and how RLlib reads the data. `content_sha256` hashes all of it except the
facts of the run that made it (time, code version), so the same config and seed give the same
content hash on any machine and any day.
"""

from __future__ import annotations

import datetime as dt
import hashlib
import json
import subprocess
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import pyarrow as pa

from rllib_office.data.errors import DatasetError
from rllib_office.data.schema import METADATA_FILE, RLLIB_READ, SCHEMA_VERSION, arrow_schema
from rllib_office.paths import PACKAGE_DIR
from rllib_office.version import __version__

# Keys that describe the run that made the dataset, not the dataset: left out of content_sha256.
RUN_KEYS = ("created_at", "package_version", "git_commit", "git_dirty", "content_sha256")
REQUIRED_KEYS = (
    "dataset_id",
    "dataset_version",
    "schema_version",
    "format",
    "columns",
    "observation_space",
    "action_space",
    "source_scenario",
    "response_names",
    "variants",
    "behaviour",
    "seeds",
    "counts",
    "files",
    "content_sha256",
)


def space_to_dict(space: gym.spaces.Box) -> dict[str, Any]:
    """A Box as JSON (bounds as float lists; float32 bounds survive the round trip exactly)."""
    if not isinstance(space, gym.spaces.Box):
        raise TypeError(f"datasets describe Box spaces only (got {type(space).__name__})")
    return {
        "type": "Box",
        "shape": list(space.shape),
        "dtype": str(space.dtype),
        "low": space.low.tolist(),
        "high": space.high.tolist(),
    }


def space_from_dict(d: dict[str, Any]) -> gym.spaces.Box:
    dtype = np.dtype(d["dtype"])
    low, high = np.asarray(d["low"], dtype), np.asarray(d["high"], dtype)
    return gym.spaces.Box(low.reshape(d["shape"]), high.reshape(d["shape"]), dtype=dtype)


def code_version() -> dict[str, Any]:
    """Package version and git commit of the code that made the dataset (None outside a checkout)."""
    root = PACKAGE_DIR.parent

    def git(*args: str) -> str | None:
        try:
            out = subprocess.run(["git", *args], cwd=root, capture_output=True, text=True, timeout=10)
        except (OSError, subprocess.TimeoutExpired):
            return None
        return out.stdout.strip() if out.returncode == 0 else None

    commit = git("rev-parse", "HEAD")
    status = git("status", "--porcelain", "--untracked-files=no") if commit else None
    return {
        "package_version": __version__,
        "git_commit": commit,
        "git_dirty": None if status is None else bool(status),
    }


def content_sha256(meta: dict[str, Any]) -> str:
    """sha256 of the canonical JSON of the metadata without the run's facts (RUN_KEYS)."""
    content = {k: v for k, v in meta.items() if k not in RUN_KEYS}
    return hashlib.sha256(json.dumps(content, sort_keys=True, separators=(",", ":")).encode()).hexdigest()


def finish(meta: dict[str, Any]) -> dict[str, Any]:
    """The metadata with the run's facts and its content hash added."""
    meta = {**meta, **code_version(), "created_at": dt.datetime.now(dt.UTC).isoformat(timespec="seconds")}
    meta["content_sha256"] = content_sha256(meta)
    return meta


def write_metadata(folder: Path, meta: dict[str, Any]) -> None:
    (folder / METADATA_FILE).write_text(json.dumps(meta, indent=1) + "\n")


def read_metadata(folder: str | Path) -> dict[str, Any]:
    """A dataset's metadata.json, checked for the keys and schema version this code reads."""
    folder = Path(folder)
    path = folder / METADATA_FILE
    if not folder.is_dir():
        raise DatasetError(f"{folder}: no such dataset folder")
    if not path.is_file():
        raise DatasetError(f"{path}: missing; not a dataset, or one whose generation did not finish")
    try:
        meta = json.loads(path.read_text())
    except (json.JSONDecodeError, UnicodeDecodeError) as exc:
        raise DatasetError(f"{path}: not valid JSON ({exc})") from None
    if not isinstance(meta, dict):
        raise DatasetError(f"{path}: expected a JSON object")
    missing = [k for k in REQUIRED_KEYS if k not in meta]
    if missing:
        raise DatasetError(f"{path}: missing keys {', '.join(missing)}")
    if meta["schema_version"] != SCHEMA_VERSION:
        raise DatasetError(
            f"{path}: schema_version {meta['schema_version']!r}; this code reads version {SCHEMA_VERSION}"
        )
    return meta


def dataset_schema(meta: dict[str, Any]) -> pa.Schema:
    """The Arrow schema a dataset's files were written in (its randomized parameters named)."""
    return arrow_schema(list(meta["config"]["randomize"]))


def dataset_spaces(folder: str | Path) -> tuple[gym.spaces.Box, gym.spaces.Box]:
    """(observation_space, action_space) of a dataset, for `config.environment(...)` offline."""
    meta = read_metadata(folder)
    return space_from_dict(meta["observation_space"]), space_from_dict(meta["action_space"])


def rllib_offline_kwargs(folder: str | Path) -> dict[str, Any]:
    """The `config.offline_data(...)` arguments that read this dataset as it is."""
    meta = read_metadata(folder)
    read = RLLIB_READ[meta["format"]]
    return {
        "input_": [str(Path(folder).resolve())],
        "input_read_method": read["input_read_method"],
        "input_read_method_kwargs": dict(read["input_read_method_kwargs"]),
        "input_compress_columns": [],  # plain arrays: RLlib otherwise expects LZ4-packed obs
    }
