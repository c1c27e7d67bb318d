"""RLlib offline input for the suite's datasets, held in memory and sampled without Ray Data.

`config.offline_data(input_=[DIR], offline_data_class=TransitionOfflineData)` keeps RLlib's
offline API (the algorithm samples `self.offline_data`, as CQL does) but replaces its generic
path, which streams rows through Ray Data and rebuilds each one as an episode (about 6,500
rows/s on 2 cores, slower than the learner consumes them), by one read of the dataset's columns
into a `TransitionReplayBuffer`. The full 768,000-day dataset is about 100 MB of arrays. Files
are read through `rllib_office.data` (the files metadata.json lists, in its format and schema),
so a damaged dataset is a one-line DatasetError naming the file.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
from ray.rllib.core.columns import Columns
from ray.rllib.offline.offline_data import OfflineData
from ray.rllib.policy.sample_batch import MultiAgentBatch

from rllib_office.data.metadata import dataset_schema, read_metadata
from rllib_office.data.reading import read_table, vectors
from rllib_office.errors import ConfigError
from rllib_office.rl.replay import TRANSITION_COLUMNS, TransitionReplayBuffer, learner_batch


def read_transitions(folders: str | list[str]) -> dict[str, np.ndarray]:
    """All transitions of one or more dataset folders, as the columns training reads."""
    parts: list[dict[str, np.ndarray]] = []
    for folder in [folders] if isinstance(folders, str) else folders:
        meta = read_metadata(folder)
        schema = dataset_schema(meta)
        obs_dim = int(np.prod(meta["observation_space"]["shape"]))
        act_dim = int(np.prod(meta["action_space"]["shape"]))
        for entry in meta["files"]:
            name = entry["name"]
            table = read_table(Path(folder) / name, meta["format"], schema, TRANSITION_COLUMNS)
            parts.append(
                {
                    Columns.OBS: vectors(table, Columns.OBS, obs_dim, name).astype(np.float32),
                    Columns.ACTIONS: vectors(table, Columns.ACTIONS, act_dim, name).astype(np.float32),
                    Columns.REWARDS: table.column(Columns.REWARDS).to_numpy().astype(np.float32),
                    Columns.NEXT_OBS: vectors(table, Columns.NEXT_OBS, obs_dim, name).astype(np.float32),
                    Columns.TERMINATEDS: table.column(Columns.TERMINATEDS).to_numpy().astype(np.bool_),
                }
            )
    return {k: np.concatenate([p[k] for p in parts]) for k in TRANSITION_COLUMNS}


def transition_buffer(folders: str | list[str], seed: int) -> TransitionReplayBuffer:
    """A replay buffer holding exactly the datasets' transitions, sampled with its own seed: the
    pretraining's offline input, and balanced replay's offline share in the fine-tuning."""
    columns = read_transitions(folders)
    buffer = TransitionReplayBuffer(len(columns[Columns.REWARDS]), seed=seed)
    buffer.add(columns)
    return buffer


class TransitionOfflineData(OfflineData):
    """OfflineData that samples uniformly from transitions read once into memory."""

    def __init__(self, config: Any) -> None:  # RLlib builds it with the algorithm's config
        self.config = config
        self.path = config.input_
        self.buffer = transition_buffer(config.input_, seed=config.seed or 0)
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
