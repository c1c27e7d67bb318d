"""Reading a dataset's files back, in either format, into the schema it was written in.

A file that cannot be parsed, or whose columns are not the ones metadata.json promises, is a
DatasetError naming the file and the column, never a pyarrow traceback.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np
import pyarrow as pa
import pyarrow.json as pajson
import pyarrow.parquet as pq

from rllib_office.data.errors import DatasetError


def read_table(path: Path, fmt: str, schema: pa.Schema, columns: Sequence[str] | None = None) -> pa.Table:
    """The file's rows (the given columns, or all), checked to have exactly the schema's columns.

    JSON has no types of its own: it is parsed with the schema's types, and a field the schema
    does not name is an error.
    """
    try:
        if fmt == "parquet":
            found = pq.read_schema(path)
            _check_columns(path, found, schema)
            return pq.read_table(path, columns=list(columns) if columns else None)
        opts = pajson.ParseOptions(explicit_schema=schema, unexpected_field_behavior="error")
        table = pajson.read_json(path, parse_options=opts)
    except DatasetError:
        raise
    except (pa.ArrowException, OSError) as exc:
        kind = "Parquet" if fmt == "parquet" else "JSON lines"
        raise DatasetError(f"{path.name}: not readable as {kind} ({str(exc).splitlines()[0]})") from None
    for name in schema.names:
        if table.column(name).null_count:
            raise DatasetError(f"{path.name}: column {name!r} is missing in {table.column(name).null_count} rows")
    return table.select(list(columns)) if columns else table


def _check_columns(path: Path, found: pa.Schema, expected: pa.Schema) -> None:
    missing = [n for n in expected.names if n not in found.names]
    extra = [n for n in found.names if n not in expected.names]
    if missing or extra:
        parts = ([f"missing column(s) {', '.join(missing)}"] if missing else []) + (
            [f"unexpected column(s) {', '.join(extra)}"] if extra else []
        )
        raise DatasetError(f"{path.name}: {'; '.join(parts)}")
    for f in expected:
        got = found.field(f.name).type
        if not got.equals(f.type):
            raise DatasetError(f"{path.name}: column {f.name!r} has type {got}, expected {f.type}")


def vectors(table: pa.Table, name: str, width: int, file: str) -> np.ndarray:
    """A list column as a (rows, width) array; a row of another length is a DatasetError."""
    col = table.column(name).combine_chunks()
    lengths = col.value_lengths().to_numpy(zero_copy_only=False)
    bad = np.flatnonzero(lengths != width)
    if bad.size:
        raise DatasetError(f"{file}: row {bad[0]}: {name} has {lengths[bad[0]]} values, expected {width}")
    return col.flatten().to_numpy(zero_copy_only=False).reshape(-1, width)
