"""RLlib offline input for transition datasets, held in memory and sampled without Ray Data.

`config.offline_data(input_=[DIR], offline_data_class=TransitionOfflineData)` keeps RLlib's
offline API (the algorithm samples `self.offline_data`, as CQL does) but replaces its generic
path, which streams rows through Ray Data and rebuilds each one as an episode (about 6,500
rows/s on 2 cores, slower than the learner consumes them), by one read of the Parquet columns
into a `TransitionReplayBuffer`. The full 768,000-day dataset is about 100 MB of arrays.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
from ray.rllib.core.columns import Columns
from ray.rllib.offline.offline_data import OfflineData
from ray.rllib.policy.sample_batch import MultiAgentBatch

from rllib_office.errors import ConfigError
from rllib_office.rl.replay import TRANSITION_COLUMNS, TransitionReplayBuffer, learner_batch


def parquet_files(paths: str | list[str]) -> list[Path]:
    """The Parquet files of one or more dataset folders (or files), sorted for repeatability."""
    files: list[Path] = []
    for p in [paths] if isinstance(paths, str) else paths:
        path = Path(p)
        if path.is_dir():
            files += sorted(path.rglob("*.parquet"))
        elif path.is_file():
            files.append(path)
        else:
            raise ConfigError(f"offline input: {path} does not exist")
    if not files:
        raise ConfigError(f"offline input: no .parquet files under {paths}")
    return files


def _matrix(table: pa.Table, column: str, source: Path) -> np.ndarray:
    """A list<float32> column as an (n, dim) float32 array; every row must have one length."""
    col = table.column(column).combine_chunks()
    if pa.types.is_fixed_size_list(col.type):
        return np.asarray(col.flatten(), np.float32).reshape(len(col), col.type.list_size)
    if not pa.types.is_list(col.type) and not pa.types.is_large_list(col.type):
        raise ConfigError(f"offline input: {source}: column {column!r} must be a list of floats (is {col.type})")
    lengths = np.diff(np.asarray(col.offsets))
    if len(lengths) and (lengths != lengths[0]).any():
        raise ConfigError(f"offline input: {source}: column {column!r} has rows of different lengths")
    dim = int(lengths[0]) if len(lengths) else 0
    return np.asarray(col.flatten(), np.float32).reshape(len(col), dim)


def read_transitions(paths: str | list[str]) -> dict[str, np.ndarray]:
    """All transitions of a dataset as columns (only the columns training reads)."""
    parts: list[dict[str, np.ndarray]] = []
    for f in parquet_files(paths):
        try:
            table = pq.read_table(f, columns=list(TRANSITION_COLUMNS))
        except (pa.ArrowInvalid, KeyError) as exc:
            raise ConfigError(f"offline input: {f}: {str(exc).splitlines()[0]}") from None
        parts.append(
            {
                Columns.OBS: _matrix(table, Columns.OBS, f),
                Columns.ACTIONS: _matrix(table, Columns.ACTIONS, f),
                Columns.REWARDS: np.asarray(table.column(Columns.REWARDS), np.float32),
                Columns.NEXT_OBS: _matrix(table, Columns.NEXT_OBS, f),
                Columns.TERMINATEDS: np.asarray(table.column(Columns.TERMINATEDS), np.bool_),
            }
        )
    return {k: np.concatenate([p[k] for p in parts]) for k in TRANSITION_COLUMNS}


class TransitionOfflineData(OfflineData):
    """OfflineData that samples uniformly from transitions read once into memory."""

    def __init__(self, config: Any) -> None:  # noqa: D107 - RLlib builds it with the algo config
        self.config = config
        self.path = config.input_
        columns = read_transitions(config.input_)
        self.buffer = TransitionReplayBuffer(len(columns[Columns.REWARDS]), seed=config.seed or 0)
        self.buffer.add(columns)
        # Attributes the Algorithm sets on its offline data (unused here: one local learner).
        self.locality_hints = None
        self.learner_handles = None
        self.module_spec = None
        self.spaces = None

    def __len__(self) -> int:
        return len(self.buffer)

    def sample(
        self, num_samples: int, return_iterator: bool = False, num_shards: int = 1, module_state: Any = None
    ) -> MultiAgentBatch:
        """A batch of `num_samples` transitions for one local learner."""
        if return_iterator or num_shards > 1:
            raise ConfigError("offline input: the transition dataset feeds one local learner (num_learners=0)")
        return learner_batch(self.buffer.sample(num_samples))
