"""`rllib-office dataset validate`: is this folder exactly the dataset its metadata.json describes?

Checks, in order, each stopping at the first fault with a DatasetError that names the file:
metadata (keys, schema version, content hash); the file list (missing and stray files);
each file's sha256 and size; its columns and types; its values (vector widths, NaN and inf,
actions and observations inside their spaces, provenance consistent with the variants, no
duplicate day); the counts per variant and per response; and, for a random sample of rows,
the rewards and observations recomputed from each row's environment variant.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa

from rllib_office.data.errors import DatasetError
from rllib_office.data.metadata import content_sha256, dataset_schema, read_metadata, space_from_dict
from rllib_office.data.plan import Variant
from rllib_office.data.reading import read_table, vectors
from rllib_office.data.schema import (
    ACTIONS,
    DAY,
    EPS_ID,
    METADATA_FILE,
    NEW_OBS,
    OBS,
    RESPONSE,
    REWARDS,
    TERMINATEDS,
    TRUNCATEDS,
    VARIANT,
)
from rllib_office.data.transitions import variant_days
from rllib_office.data.writer import file_sha256
from rllib_office.sim.env import OfficeEnv
from rllib_office.sim.scenario import Scenario

# Rewards are stored as float32; the recomputed float64 reward must round to the same value.
REWARD_RTOL = 1e-6


@dataclass(frozen=True)
class ValidationReport:
    path: Path
    files: int
    rows: int
    recomputed_rows: int
    content_sha256: str


def validate_dataset(path: str | Path, sample: int = 4096, seed: int = 0) -> ValidationReport:
    """Every check above; `sample` rows (0: all) have their transitions recomputed."""
    path = Path(path)
    meta = read_metadata(path)
    if content_sha256(meta) != meta["content_sha256"]:
        raise DatasetError(f"{path / METADATA_FILE}: content_sha256 does not match its contents (edited?)")
    _check_file_list(path, meta)
    ctx = _Context(meta)
    total = sum(f["rows"] for f in meta["files"])
    rng = np.random.default_rng(seed)
    recomputed = 0
    for entry in meta["files"]:
        file = path / entry["name"]
        _check_checksum(file, entry)
        table = read_table(file, meta["format"], ctx.schema)
        if table.num_rows != entry["rows"]:
            raise DatasetError(f"{entry['name']}: {table.num_rows} rows, metadata.json says {entry['rows']}")
        rows = _check_values(table, entry["name"], ctx)
        k = table.num_rows if sample <= 0 else min(table.num_rows, -(-sample * table.num_rows // total))
        picked = np.sort(rng.choice(table.num_rows, size=k, replace=False))
        _recompute(rows, picked, entry["name"], ctx)
        recomputed += k
    _check_counts(ctx)
    return ValidationReport(path, len(meta["files"]), total, recomputed, meta["content_sha256"])


class _Context:
    """What every file is checked against, and what accumulates across files."""

    def __init__(self, meta: dict[str, Any]) -> None:
        self.meta = meta
        self.variants = [Variant.from_dict(v) for v in meta["variants"]]
        self.response_names = list(meta["response_names"])
        self.params = list(meta["config"]["randomize"])
        self.schema = dataset_schema(meta)
        if {f.name: str(f.type) for f in self.schema} != meta["columns"]:
            raise DatasetError(f"{METADATA_FILE}: its columns are not this code's schema {meta['schema_version']}")
        self.obs_space = space_from_dict(meta["observation_space"])
        self.act_space = space_from_dict(meta["action_space"])
        self.base = Scenario.model_validate(meta["source_scenario"])
        self.rows_per_variant = np.zeros(len(self.variants), dtype=np.int64)
        self.seen = np.zeros(sum(v.days for v in self.variants), dtype=bool)
        self.offset = np.concatenate([[0], np.cumsum([v.days for v in self.variants])])


def _check_file_list(path: Path, meta: dict[str, Any]) -> None:
    listed = [f["name"] for f in meta["files"]]
    present = {p.name for p in path.iterdir()} - {METADATA_FILE}
    missing = [n for n in listed if n not in present]
    if missing:
        raise DatasetError(f"{missing[0]}: missing (listed in {METADATA_FILE}; {len(missing)} missing in all)")
    extra = sorted(present - set(listed))
    if extra:
        raise DatasetError(f"{extra[0]}: not listed in {METADATA_FILE} (a stray file; {len(extra)} in all)")


def _check_checksum(file: Path, entry: dict[str, Any]) -> None:
    size = file.stat().st_size
    if size != entry["bytes"]:
        raise DatasetError(f"{file.name}: {size} bytes, {METADATA_FILE} says {entry['bytes']} (truncated?)")
    digest = file_sha256(file)
    if digest != entry["sha256"]:
        raise DatasetError(
            f"{file.name}: sha256 {digest[:12]}... differs from {METADATA_FILE}'s {entry['sha256'][:12]}... "
            "(the file changed after it was written)"
        )


def _check_values(table: pa.Table, name: str, ctx: _Context) -> dict[str, np.ndarray]:
    """The file's columns as arrays, after the checks that need no simulator."""
    rows = {c: vectors(table, c, int(np.prod(ctx.obs_space.shape)), name) for c in (OBS, NEW_OBS)}
    rows[ACTIONS] = vectors(table, ACTIONS, int(np.prod(ctx.act_space.shape)), name)
    for c in (REWARDS, TERMINATEDS, TRUNCATEDS, VARIANT, DAY, RESPONSE, EPS_ID, *ctx.params):
        rows[c] = table.column(c).to_numpy(zero_copy_only=False)
    for c in (OBS, NEW_OBS, ACTIONS, REWARDS, *ctx.params):
        bad = np.flatnonzero(~np.isfinite(rows[c]).reshape(len(rows[c]), -1).all(axis=1))
        if bad.size:
            raise DatasetError(f"{name}: row {bad[0]}: {c} holds NaN or inf ({bad.size} rows)")
    for c, space in ((ACTIONS, ctx.act_space), (OBS, ctx.obs_space), (NEW_OBS, ctx.obs_space)):
        bad = np.flatnonzero(((rows[c] < space.low.ravel()) | (rows[c] > space.high.ravel())).any(axis=1))
        if bad.size:
            raise DatasetError(f"{name}: row {bad[0]}: {c} outside its space {space} ({bad.size} rows)")
    v, day = rows[VARIANT].astype(np.int64), rows[DAY].astype(np.int64)
    bad = np.flatnonzero((v < 0) | (v >= len(ctx.variants)))
    if bad.size:
        raise DatasetError(f"{name}: row {bad[0]}: variant {v[bad[0]]} is not in {METADATA_FILE}")
    days = np.array([x.days for x in ctx.variants])[v]
    bad = np.flatnonzero((day < 0) | (day >= days))
    if bad.size:
        raise DatasetError(f"{name}: row {bad[0]}: day {day[bad[0]]} outside variant {v[bad[0]]}'s days")
    expected = {RESPONSE: np.array([ctx.response_names.index(x.response) for x in ctx.variants])[v]}
    expected |= {p: np.array([x.params[p] for x in ctx.variants])[v] for p in ctx.params}
    expected[EPS_ID] = np.char.add(np.char.add(f"{ctx.meta['dataset_id']}-v", v.astype(str)), "d")
    expected[EPS_ID] = np.char.add(expected[EPS_ID], day.astype(str)).astype(object)
    for c, want in expected.items():
        bad = np.flatnonzero(rows[c] != want)
        if bad.size:
            raise DatasetError(
                f"{name}: row {bad[0]}: {c} is {rows[c][bad[0]]!r}, variant {v[bad[0]]} has {want[bad[0]]!r}"
            )
    key = ctx.offset[v] + day
    ordered = np.sort(key)
    dup = np.flatnonzero(ctx.seen[key] | np.isin(key, ordered[1:][ordered[1:] == ordered[:-1]]))
    if dup.size:
        raise DatasetError(f"{name}: row {dup[0]}: variant {v[dup[0]]} day {day[dup[0]]} appears twice")
    ctx.seen[key] = True
    np.add.at(ctx.rows_per_variant, v, 1)
    return rows


def _recompute(rows: dict[str, np.ndarray], picked: np.ndarray, name: str, ctx: _Context) -> None:
    """The picked rows' transitions recomputed from their variants' environments."""
    variant = rows[VARIANT][picked]
    for v in np.unique(variant):
        idx = picked[variant == v]
        env = OfficeEnv(ctx.variants[v].scenario(ctx.base))
        if env.observation_space != ctx.obs_space or env.action_space != ctx.act_space:
            raise DatasetError(f"{METADATA_FILE}: its spaces are not those of variant {v}'s environment")
        days = variant_days(env, rows[ACTIONS][idx])
        checks = {
            REWARDS: ~np.isclose(rows[REWARDS][idx], days.rewards, rtol=REWARD_RTOL, atol=0),
            OBS: (rows[OBS][idx] != days.obs).any(axis=1),
            NEW_OBS: (rows[NEW_OBS][idx] != days.new_obs).any(axis=1),
            TERMINATEDS: rows[TERMINATEDS][idx] != days.terminated,
            TRUNCATEDS: rows[TRUNCATEDS][idx] != days.truncated,
        }
        for c, bad in checks.items():
            if bad.any():
                i = idx[np.flatnonzero(bad)[0]]
                raise DatasetError(
                    f"{name}: row {i}: {c} differs from the environment's (variant {v}: "
                    f"{ctx.variants[v].overrides()}); the data or the simulator changed"
                )


def _check_counts(ctx: _Context) -> None:
    for v in ctx.variants:
        if ctx.rows_per_variant[v.index] != v.days:
            raise DatasetError(
                f"{METADATA_FILE}: variant {v.index} has {ctx.rows_per_variant[v.index]} rows, expected {v.days}"
            )
    per_response = ctx.meta["counts"]["per_response"]
    for response, c in per_response.items():
        got = sum(v.days for v in ctx.variants if v.response == response)
        if got != c["transitions"]:
            raise DatasetError(f"{METADATA_FILE}: {response} has {got} transitions, counts say {c['transitions']}")
