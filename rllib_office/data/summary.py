"""`rllib-office dataset inspect`: what a dataset holds, read from its metadata and two columns.

Counts and spaces come from metadata.json; reward statistics and parameter ranges per response
type are computed from the files themselves (only the columns they need), so they describe the
data as it is on disk. `validate` is the command that says whether to trust it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from rllib_office.data.metadata import read_metadata
from rllib_office.data.reading import read_table
from rllib_office.data.schema import RESPONSE, REWARDS, arrow_schema


def dataset_summary(path: str | Path) -> dict[str, Any]:
    """Counts, spaces, behaviour, provenance, and per response: rewards and parameter ranges."""
    path = Path(path)
    meta = read_metadata(path)
    params = list(meta["config"]["randomize"])
    schema = arrow_schema(params)
    wanted = [RESPONSE, REWARDS, *params]
    tables = [read_table(path / f["name"], meta["format"], schema, wanted) for f in meta["files"]]
    columns = {c: np.concatenate([t.column(c).to_numpy(zero_copy_only=False) for t in tables]) for c in wanted}
    per_response = {}
    for response, counts in meta["counts"]["per_response"].items():
        mask = columns[RESPONSE] == meta["response_names"].index(response)
        r = columns[REWARDS][mask].astype(np.float64)
        entry: dict[str, Any] = {"transitions": int(mask.sum()), "variants": counts["variants"]}
        if r.size:
            entry["reward"] = {"mean": r.mean(), "std": r.std(), "min": r.min(), "max": r.max()}
        values = {p: columns[p][mask] for p in params if r.size}
        entry["params"] = {p: {"min": x.min(), "max": x.max()} for p, x in values.items()}
        per_response[response] = entry
    return {
        "path": str(path),
        "dataset_id": meta["dataset_id"],
        "dataset_version": meta["dataset_version"],
        "format": meta["format"],
        "transitions": meta["counts"]["transitions"],
        "variants": meta["counts"]["variants"],
        "files": len(meta["files"]),
        "bytes": sum(f["bytes"] for f in meta["files"]),
        "observation_space": meta["observation_space"],
        "action_space": meta["action_space"],
        "behaviour": meta["behaviour"],
        "scenario": meta["source_scenario"]["name"],
        "seed": meta["seeds"]["seed"],
        "created_at": meta.get("created_at"),
        "git_commit": meta.get("git_commit"),
        "content_sha256": meta["content_sha256"],
        "per_response": per_response,
    }


def _space(d: dict[str, Any]) -> str:
    return f"Box({min(d['low']):g}, {max(d['high']):g}, {tuple(d['shape'])}, {d['dtype']})"


def summary_text(s: dict[str, Any]) -> str:
    """The summary as a few lines and a table, for the terminal."""
    lines = [
        f"dataset {s['dataset_id']} v{s['dataset_version']} ({s['format']}, {s['files']} files, "
        f"{s['bytes'] / 1e6:.1f} MB) at {s['path']}",
        f"{s['transitions']:,} transitions from {s['variants']} variants of scenario {s['scenario']!r}; "
        f"behaviour {s['behaviour']['name']}; seed {s['seed']}",
        f"observation {_space(s['observation_space'])}; action {_space(s['action_space'])}",
        f"created {s['created_at']} at commit {(s['git_commit'] or 'unknown')[:12]}; "
        f"content sha256 {s['content_sha256'][:16]}",
    ]
    head = f"{'response':<22}{'rows':>9}{'variants':>9}{'reward mean':>13}{'std':>8}{'min':>9}{'max':>9}  params"
    lines += ["", head, "-" * len(head)]
    for name, e in s["per_response"].items():
        r = e.get("reward", {k: float("nan") for k in ("mean", "std", "min", "max")})
        params = ", ".join(f"{p} [{v['min']:.3g}, {v['max']:.3g}]" for p, v in e["params"].items())
        lines.append(
            f"{name:<22}{e['transitions']:>9,}{e['variants']:>9}{r['mean']:>13.4f}{r['std']:>8.4f}"
            f"{r['min']:>9.4f}{r['max']:>9.4f}  {params}"
        )
    return "\n".join(lines) + "\n"
