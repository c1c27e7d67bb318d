"""`rllib-office dataset generate`: a config's transitions, one Ray task per shard of variants.

Each task simulates its variants with the batched simulator (no per-day Python loop), writes its
files into a hidden `.NAME.incomplete-XXXX` folder beside the destination and returns their
checksums; the driver writes metadata.json last and publishes the folder with one rename. A
crash or Ctrl-C therefore never leaves a folder that looks like a finished dataset: the
destination either does not exist or holds a complete one. Tasks write to the driver's file
system, so on a cluster the destination must be shared storage.
"""

from __future__ import annotations

import os
import resource
import shutil
import uuid
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc

from rllib_office.data.behaviour import BehaviourContext, BehaviourFn, get_behaviour
from rllib_office.data.config import DatasetConfig, load_dataset_config
from rllib_office.data.metadata import finish, space_to_dict, write_metadata
from rllib_office.data.plan import (
    BEHAVIOUR_STREAM,
    PARAMS_STREAM,
    SHUFFLE_STREAM,
    Variant,
    plan_shards,
    plan_variants,
    stream,
)
from rllib_office.data.schema import (
    ACTIONS,
    DAY,
    EPS_ID,
    METADATA_FILE,
    NEW_OBS,
    OBS,
    RESPONSE,
    REWARDS,
    RLLIB_READ,
    SCHEMA_VERSION,
    TERMINATEDS,
    TRUNCATEDS,
    VARIANT,
    arrow_schema,
)
from rllib_office.data.transitions import check_actions, variant_days
from rllib_office.data.writer import FileRecord, to_table, write_files
from rllib_office.errors import ConfigError
from rllib_office.sim.env import OfficeEnv
from rllib_office.sim.scenario import Scenario

CANCEL_WAIT_S = 10.0


@dataclass(frozen=True)
class ShardJob:
    """Everything one task needs: picklable, so Ray ships it to any worker."""

    shard: int
    variants: tuple[Variant, ...]
    base: Scenario
    config: DatasetConfig
    behaviour: BehaviourFn
    spaces: tuple[dict[str, Any], dict[str, Any]]  # the (observation, action) spaces every variant must have
    folder: str


@dataclass(frozen=True)
class ShardResult:
    shard: int
    rows: int
    files: tuple[FileRecord, ...]
    pid: int  # the worker process, and its peak resident memory (for the benchmark)
    peak_rss_bytes: int


def variant_columns(job: ShardJob, v: Variant) -> dict[str, np.ndarray]:
    """One variant's days as columns (vector columns as 2-D arrays), in day order."""
    env = OfficeEnv(v.scenario(job.base))
    if (space_to_dict(env.observation_space), space_to_dict(env.action_space)) != job.spaces:
        raise ConfigError(f"variant {v.index} ({v.overrides()}): its spaces differ from variant 0's")
    rng = stream(job.config.seed, BEHAVIOUR_STREAM, v.index)
    ctx = BehaviourContext(env, v.index, v.days, rng, dict(job.config.behaviour.options))
    actions = check_actions(job.behaviour(ctx), env, v.days, f"behaviour {job.config.behaviour.name!r}")
    days, n = variant_days(env, actions), v.days
    return {
        OBS: np.broadcast_to(days.obs, (n, days.obs.size)),
        ACTIONS: actions,
        REWARDS: days.rewards,
        NEW_OBS: np.broadcast_to(days.new_obs, (n, days.new_obs.size)),
        TERMINATEDS: np.full(n, days.terminated),
        TRUNCATEDS: np.full(n, days.truncated),
        VARIANT: np.full(n, v.index, dtype=np.int32),
        RESPONSE: np.full(n, list(job.config.responses).index(v.response), dtype=np.int8),
        DAY: np.arange(n, dtype=np.int32),
        **{p: np.full(n, value) for p, value in v.params.items()},
    }


def shard_table(job: ShardJob) -> pa.Table:
    """The shard's rows: its variants' days in variant order, then shuffled if the config asks."""
    parts = [variant_columns(job, v) for v in job.variants]
    columns = {k: np.concatenate([p[k] for p in parts]) for k in parts[0]}
    if job.config.shuffle:
        order = stream(job.config.seed, SHUFFLE_STREAM, job.shard).permutation(len(columns[REWARDS]))
        columns = {k: a[order] for k, a in columns.items()}
    columns[EPS_ID] = eps_ids(job.config.id, columns[VARIANT], columns[DAY])
    return to_table(columns, arrow_schema(list(job.config.randomize)))


def eps_ids(dataset_id: str, variant: np.ndarray, day: np.ndarray) -> pa.Array:
    """`ID-vVARIANT-dDAY`: unique within a dataset and across datasets of different ids."""
    return pc.binary_join_element_wise(
        f"{dataset_id}-v",
        pc.cast(pa.array(variant), pa.string()),
        "d",
        pc.cast(pa.array(day), pa.string()),
        "",
    )


def run_shard(job: ShardJob) -> ShardResult:
    """One Ray task: build the shard's rows and write its files into the job's folder."""
    table = shard_table(job)
    files = write_files(table, Path(job.folder), job.shard, job.config.format, job.config.rows_per_file)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # Linux reports KiB
    return ShardResult(job.shard, table.num_rows, tuple(files), os.getpid(), peak)


def check_destination(out: Path, overwrite: bool) -> None:
    """Refuse to replace anything but a dataset (or an empty folder), and a dataset unless asked."""
    if not out.exists():
        return
    is_dataset = (out / METADATA_FILE).is_file()
    if not out.is_dir() or not (is_dataset or not any(out.iterdir())):
        raise ConfigError(f"{out}: exists and is not a dataset; choose another --out")
    if is_dataset and not overwrite:
        raise ConfigError(f"{out}: a dataset already exists there; pass --overwrite to replace it")


def publish(tmp: Path, out: Path) -> None:
    """Move the finished folder into place; an existing dataset is moved aside, then deleted."""
    old = None
    if out.exists():
        old = out.parent / f".{out.name}.replaced-{uuid.uuid4().hex[:8]}"
        out.rename(old)
    tmp.rename(out)
    if old is not None:
        shutil.rmtree(old)


def dataset_metadata(
    config: DatasetConfig,
    base: Scenario,
    variants: list[Variant],
    results: list[ShardResult],
    spaces: tuple[dict[str, Any], dict[str, Any]],
) -> dict[str, Any]:
    """metadata.json's content before the run's facts (see metadata.py)."""
    counts = config.counts_per_response()
    per_variant = {r: sum(v.response == r for v in variants) for r in counts}
    schema = arrow_schema(list(config.randomize))
    return {
        "dataset_id": config.id,
        "dataset_version": config.version,
        "description": config.description,
        "schema_version": SCHEMA_VERSION,
        "format": config.format,
        "columns": {f.name: str(f.type) for f in schema},
        "rllib": RLLIB_READ[config.format],
        "observation_space": spaces[0],
        "action_space": spaces[1],
        "config": config.model_dump(mode="json"),
        "source_scenario": base.model_dump(mode="json"),
        "response_names": list(config.responses),
        "variants": [v.as_dict() for v in variants],
        "behaviour": config.behaviour.model_dump(mode="json"),
        "seeds": {
            "seed": config.seed,
            "streams": "numpy default_rng(SeedSequence(seed, spawn_key=(stream, index))): stream "
            f"{PARAMS_STREAM} = a variant's parameters, {BEHAVIOUR_STREAM} = its behaviour, "
            f"{SHUFFLE_STREAM} = a shard's row order",
        },
        "counts": {
            "transitions": sum(r.rows for r in results),
            "episodes": sum(r.rows for r in results),
            "variants": len(variants),
            "shards": len(results),
            "files": sum(len(r.files) for r in results),
            "per_response": {r: {"transitions": counts[r], "variants": per_variant[r]} for r in counts},
        },
        "files": [f.as_dict() for r in results for f in r.files],
    }


def generate_dataset(
    config: str | Path | DatasetConfig,
    out: str | Path,
    *,
    overwrite: bool = False,
    progress: bool = True,
    num_cpus: int | None = None,
    on_result: Callable[[ShardResult], None] | None = None,
    **overrides: Any,
) -> Path:
    """Generate `config` (a name, YAML path or config; fields overridable) into `out` (a folder,
    or a storage URI: made in its mirror on this machine, then uploaded, metadata.json last so a
    reader never sees a half-made dataset); returns the folder (the URI's mirror)."""
    from rllib_office.storage import exists, is_uri, location

    if is_uri(out):
        loc = location(out)
        if exists(f"{loc.uri}/{METADATA_FILE}") and not overwrite:
            raise ConfigError(f"{loc.uri}: a dataset already exists there; pass --overwrite to replace it")
        made = generate_dataset(
            config, loc.local, overwrite=True, progress=progress, num_cpus=num_cpus, on_result=on_result, **overrides
        )
        loc.push(last=METADATA_FILE)
        return made
    config = load_dataset_config(config, **overrides)
    out = Path(out).resolve()
    check_destination(out, overwrite)
    base = config.source_scenario()
    variants = plan_variants(config, base)
    env0 = OfficeEnv(variants[0].scenario(base))
    spaces = (space_to_dict(env0.observation_space), space_to_dict(env0.action_space))
    behaviour = get_behaviour(config.behaviour.name)
    out.parent.mkdir(parents=True, exist_ok=True)
    tmp = out.parent / f".{out.name}.incomplete-{uuid.uuid4().hex[:8]}"
    tmp.mkdir()
    jobs = [
        ShardJob(s, shard, base, config, behaviour, spaces, str(tmp))
        for s, shard in enumerate(plan_shards(config, variants))
    ]
    try:
        results = _run_jobs(jobs, config.transitions, progress, num_cpus, on_result)
        if sum(r.rows for r in results) != config.transitions:  # a bug, never the user's
            raise AssertionError(f"wrote {sum(r.rows for r in results)} rows, expected {config.transitions}")
        write_metadata(tmp, finish(dataset_metadata(config, base, variants, results, spaces)))
        check_destination(out, overwrite)  # something may have appeared there meanwhile
        publish(tmp, out)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return out


def _run_jobs(
    jobs: list[ShardJob],
    total: int,
    progress: bool,
    num_cpus: int | None,
    on_result: Callable[[ShardResult], None] | None,
) -> list[ShardResult]:
    """The shards as Ray tasks (1 CPU each), a progress bar in rows; cancelled on any exception."""
    from rllib_office.progress import progress_bar
    from rllib_office.ray_setup import init_ray

    ray = init_ray(num_cpus=num_cpus)
    task = ray.remote(num_cpus=1, max_retries=0)(run_shard)
    pending = [task.remote(job) for job in jobs]
    results: list[ShardResult] = []
    try:
        with progress_bar(total, f"dataset {jobs[0].config.id}", "rows", unit_scale=True, disable=not progress) as bar:
            while pending:
                done, pending = ray.wait(pending, num_returns=1)
                result = _unwrap(ray, done[0])
                results.append(result)
                if on_result is not None:
                    on_result(result)
                bar.update(result.rows)
    except BaseException:
        for ref in pending:
            ray.cancel(ref, force=True)
        if pending:  # let the cancelled tasks stop before the caller deletes their folder
            ray.wait(pending, num_returns=len(pending), timeout=CANCEL_WAIT_S)
        raise
    return sorted(results, key=lambda r: r.shard)


def _unwrap(ray: Any, ref: Any) -> ShardResult:
    """The task's result; a user error raised inside a task surfaces as itself, not as a RayTaskError."""
    try:
        return ray.get(ref)
    except ray.exceptions.RayTaskError as exc:
        cause = getattr(exc, "cause", None)
        if isinstance(cause, ConfigError):
            raise cause from None
        raise
