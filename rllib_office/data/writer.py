"""Columns to Arrow, Arrow to files of bounded size, each file's bytes hashed as written.

Files are serialized in memory, hashed, then written once, so the checksum in metadata.json is
of exactly the bytes on disk. Parquet files are deterministic (no timestamps): the same rows
give the same bytes, which is what makes a dataset's content hash reproducible.
"""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

from rllib_office.data.schema import VECTOR_COLUMNS, file_name


@dataclass(frozen=True)
class FileRecord:
    """One data file as metadata.json lists it."""

    name: str
    rows: int
    bytes: int
    sha256: str

    def as_dict(self) -> dict[str, object]:
        return {"name": self.name, "rows": self.rows, "bytes": self.bytes, "sha256": self.sha256}


def list_column(values: np.ndarray) -> pa.ListArray:
    """A (rows, k) float32 array as `list<float32>` (RLlib's type for vectors), without copying rows."""
    rows, k = values.shape
    offsets = pa.array(np.arange(0, rows * k + 1, k, dtype=np.int32))
    return pa.ListArray.from_arrays(offsets, pa.array(values.reshape(-1)))


def to_table(columns: dict[str, np.ndarray | pa.Array], schema: pa.Schema) -> pa.Table:
    """An Arrow table in the schema's column order; vector columns given as 2-D arrays."""
    arrays = []
    for f in schema:
        col = columns[f.name]
        if f.name in VECTOR_COLUMNS:
            col = list_column(np.ascontiguousarray(col))
        arrays.append(pa.array(col, type=f.type) if isinstance(col, np.ndarray) else col.cast(f.type))
    return pa.Table.from_arrays(arrays, schema=schema)


def serialize(table: pa.Table, fmt: str) -> bytes:
    """The file's bytes: Parquet (pyarrow's defaults), or JSON lines with one object per row."""
    if fmt == "parquet":
        sink = pa.BufferOutputStream()
        pq.write_table(table, sink)
        return sink.getvalue().to_pybytes()
    lines = (json.dumps(row, separators=(",", ":")) for row in table.to_pylist())
    return ("\n".join(lines) + "\n").encode()


def write_files(table: pa.Table, folder: Path, shard: int, fmt: str, rows_per_file: int) -> list[FileRecord]:
    """The table cut into files of at most `rows_per_file` rows, in order."""
    records = []
    for index, start in enumerate(range(0, table.num_rows, rows_per_file)):
        data = serialize(table.slice(start, rows_per_file), fmt)
        name = file_name(shard, index, fmt)
        (folder / name).write_bytes(data)
        records.append(FileRecord(name, min(rows_per_file, table.num_rows - start), len(data), sha256(data)))
    return records


def sha256(data: bytes) -> str:
    return hashlib.sha256(data).hexdigest()


def file_sha256(path: Path, chunk: int = 1 << 22) -> str:
    """A file's sha256, read in chunks (validate never loads a whole file twice)."""
    h = hashlib.sha256()
    with path.open("rb") as f:
        while block := f.read(chunk):
            h.update(block)
    return h.hexdigest()
