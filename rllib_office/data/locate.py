"""Where a dataset lives: the one rule every command follows.

A config's `dataset:` (and `rllib-office dataset generate NAME` without `--out`) is either

- a NAME of a shipped dataset config (`tune_configs/datasets/NAME.yaml`): the dataset lives in
  `offline_data/NAME` at the repository root, or under `$RLLIB_OFFICE_DATA` when that is set;
  a sweep that needs it and finds it missing generates it there from that config;
- or a folder path (anything with a `/`, or `~`): used as it is, relative to the working folder;
- or a storage URI (`s3://bucket/data/NAME`, rllib_office.storage): read from its copy on this
  machine, downloaded whole the first time.

So `rllib-office quickstart`, `rllib-office sweep quickstart` and `rllib-office train` of an
experiment naming `quickstart` all read the same folder.
"""

from __future__ import annotations

import os
from pathlib import Path

from rllib_office.paths import DATASET_CONFIG_DIR, DATASET_DIR

DATA_ENV = "RLLIB_OFFICE_DATA"  # where named datasets live, when not `offline_data/`


def data_root() -> Path:
    """The folder of named datasets: `$RLLIB_OFFICE_DATA`, else `offline_data/` of the repository."""
    return Path(os.environ[DATA_ENV]).expanduser().resolve() if os.environ.get(DATA_ENV) else DATASET_DIR


def dataset_name(value: str) -> str | None:
    """The shipped dataset config `value` names, or None when `value` is a path."""
    if "/" in value or value.startswith((".", "~")) or value.endswith((".yaml", ".yml")):
        return None
    return value if (DATASET_CONFIG_DIR / f"{value}.yaml").exists() else None


def dataset_location(value: str) -> Path:
    """The absolute folder of a dataset given by name, path or URI (see the module's docstring)."""
    from rllib_office.storage import is_uri, local_copy

    if is_uri(value):
        return local_copy(value)
    name = dataset_name(value)
    if name is not None:
        return data_root() / name
    return Path(value).expanduser().resolve()


def has_dataset(folder: Path) -> bool:
    """A published dataset is there (its metadata.json is written last)."""
    return (folder / "metadata.json").exists()


def check_readable(folder: Path) -> dict:
    """The dataset's metadata, once every file it lists is there with its size: what a run
    checks before Ray starts (seconds for any size; `rllib-office dataset validate` does the
    checksums and recomputes rows)."""
    from rllib_office.data.errors import DatasetError
    from rllib_office.data.metadata import read_metadata
    from rllib_office.data.schema import METADATA_FILE

    meta = read_metadata(folder)
    for entry in meta["files"]:
        file = folder / entry["name"]
        if not file.is_file():
            raise DatasetError(f"{file}: missing (listed in {METADATA_FILE}); the dataset is damaged, make it again")
        if file.stat().st_size != entry["bytes"]:
            raise DatasetError(
                f"{file}: {file.stat().st_size} bytes, {METADATA_FILE} says {entry['bytes']}; "
                "the dataset is damaged, make it again"
            )
    return meta
