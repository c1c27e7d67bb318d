"""The on-disk format of an offline dataset: columns, types, file names, the format's version.

The first seven columns are the ones RLlib's offline input reads as they are (one row, one
one-step episode); the provenance columns after them say where each row came from, so a row can
be traced to its environment variant and its reward recomputed. RLlib keeps unknown columns as
extra model outputs, so the provenance travels with the data without a read schema.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import pyarrow as pa

from rllib_office.errors import ConfigError

# Bump when a column, a type, the file layout or the metadata's keys change meaning.
SCHEMA_VERSION = 1

METADATA_FILE = "metadata.json"

# RLlib's column names (`ray.rllib.core.columns.Columns`; the round-trip test checks they match).
OBS, ACTIONS, REWARDS, NEW_OBS = "obs", "actions", "rewards", "new_obs"
TERMINATEDS, TRUNCATEDS, EPS_ID = "terminateds", "truncateds", "eps_id"
RLLIB_COLUMNS: dict[str, pa.DataType] = {
    OBS: pa.list_(pa.float32()),
    ACTIONS: pa.list_(pa.float32()),
    REWARDS: pa.float32(),
    NEW_OBS: pa.list_(pa.float32()),
    TERMINATEDS: pa.bool_(),
    TRUNCATEDS: pa.bool_(),
    EPS_ID: pa.string(),
}
VECTOR_COLUMNS = (OBS, ACTIONS, NEW_OBS)

# Provenance: the variant's index in metadata.json's `variants`, its response model (an index in
# metadata.json's `response_names`), the day's index within the variant; then one float64 column
# per randomized scenario parameter (its exact value). All numeric: RLlib hands extra columns to
# the learner as tensors, and a string column stops training there (seen with CQL on 2.60).
VARIANT, RESPONSE, DAY = "variant", "response", "day"
PROVENANCE_COLUMNS: dict[str, pa.DataType] = {VARIANT: pa.int32(), RESPONSE: pa.int8(), DAY: pa.int32()}
PARAM_TYPE = pa.float64()

Format = Literal["parquet", "json"]
FILE_SUFFIX: dict[str, str] = {"parquet": ".parquet", "json": ".jsonl"}
# What RLlib's `config.offline_data(...)` needs to read each format from the dataset folder. JSON
# names the extension so that Ray Data's `read_json` skips metadata.json.
RLLIB_READ: dict[str, dict] = {
    "parquet": {"input_read_method": "read_parquet", "input_read_method_kwargs": {}},
    "json": {"input_read_method": "read_json", "input_read_method_kwargs": {"file_extensions": ["jsonl"]}},
}


def arrow_schema(params: Sequence[str]) -> pa.Schema:
    """The full schema of a dataset whose randomized parameters are `params` (in that order)."""
    clash = set(params) & (set(RLLIB_COLUMNS) | set(PROVENANCE_COLUMNS))
    if clash:
        raise ConfigError(f"randomize: parameter names {sorted(clash)} clash with the dataset's columns")
    fields = {**RLLIB_COLUMNS, **PROVENANCE_COLUMNS, **{p: PARAM_TYPE for p in params}}
    return pa.schema([pa.field(name, typ, nullable=False) for name, typ in fields.items()])


def file_name(shard: int, index: int, fmt: str) -> str:
    """`part-SSSSS-III.parquet`: sorted names list the rows in shard order."""
    return f"part-{shard:05d}-{index:03d}{FILE_SUFFIX[fmt]}"
