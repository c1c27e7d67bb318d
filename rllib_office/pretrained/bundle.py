"""A pretrained policy kept as data: its RLModule's tensors in safetensors, checked on load.

An RLlib checkpoint is pickles (code, when unpickled): fine for a run's own checkpoints, not
for a file shipped with the package or passed between people. A bundle is the weights alone
(`module.safetensors`: each module's parameters and SAC's temperature), what made them
(`bundle.json`: the command, the pretraining's experiment and its evaluation, the sha256 of the
weights), and the two files a fine-tuning reads of its pretraining (its `experiment.json`, whose
dataset balanced replay draws from, and the office counts of its simulated days). Reading one
checks the sha256 before any tensor is used. numpy and safetensors only: no Ray, no torch.
"""

from __future__ import annotations

import hashlib
import json
import shutil
from pathlib import Path
from typing import Any

import numpy as np

from rllib_office.errors import ConfigError

BUNDLE_FILE = "bundle.json"
WEIGHTS_FILE = "module.safetensors"
ALPHA_PREFIX = "log_alpha/"  # a tensor key `log_alpha/MODULE_ID`: SAC's temperature (log) of that module


def is_bundle(folder: str | Path) -> bool:
    return (Path(folder) / BUNDLE_FILE).exists()


def sha256_of(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def write_bundle(
    out: Path,
    weights: dict[str, dict[str, np.ndarray]],
    log_alpha: dict[str, float] | None,
    about: dict[str, Any],
    keep: list[Path],
) -> dict[str, Any]:
    """Writes the bundle into `out` (made afresh: a folder written in full, then renamed into
    place); `weights`: module id -> parameter name -> array; `keep`: files copied beside (the
    pretraining's experiment.json and office counts). Returns bundle.json's content."""
    from safetensors.numpy import save_file

    tensors = {f"{mid}/{name}": np.ascontiguousarray(a) for mid, ps in weights.items() for name, a in ps.items()}
    for mid, value in (log_alpha or {}).items():
        tensors[f"{ALPHA_PREFIX}{mid}"] = np.asarray([value], dtype=np.float32)
    tmp = out.with_name(f".{out.name}.incomplete")
    shutil.rmtree(tmp, ignore_errors=True)
    tmp.mkdir(parents=True)
    save_file(tensors, str(tmp / WEIGHTS_FILE))
    for path in keep:
        shutil.copy2(path, tmp / path.name)
    meta = {**about, "weights": WEIGHTS_FILE, "sha256": sha256_of(tmp / WEIGHTS_FILE), "modules": sorted(weights)}
    (tmp / BUNDLE_FILE).write_text(json.dumps(meta, indent=2) + "\n")
    shutil.rmtree(out, ignore_errors=True)
    tmp.rename(out)
    return meta


def verify_bundle(folder: str | Path) -> dict[str, Any]:
    """bundle.json, once the weights' sha256 equals the one it names; anything else is one line
    (ConfigError) that says how the bundle is made again. Seconds for any bundle: a run checks
    its `init_from` so before Ray starts."""
    folder = Path(folder)
    try:
        meta = json.loads((folder / BUNDLE_FILE).read_text())
        path = folder / meta["weights"]
        expected = meta["sha256"]
    except (OSError, ValueError, KeyError, TypeError) as exc:
        raise ConfigError(f"{folder / BUNDLE_FILE}: not a readable pretrained bundle ({exc})") from None
    remake = meta.get("made_by", "rllib-office export-weights RUN OUT")
    if not path.exists():
        raise ConfigError(f"{folder}: {meta['weights']} named in {BUNDLE_FILE} is missing; make it with `{remake}`")
    found = sha256_of(path)
    if found != expected:
        raise ConfigError(
            f"{path}: sha256 {found[:12]}... is not the {expected[:12]}... that {BUNDLE_FILE} names "
            f"(a damaged or changed file); make it again with `{remake}`"
        )
    return meta


def read_bundle(folder: str | Path) -> tuple[dict[str, dict[str, np.ndarray]], dict[str, float], dict[str, Any]]:
    """(module id -> parameter -> array, module id -> log alpha, bundle.json), the sha256
    checked first (`verify_bundle`)."""
    from safetensors.numpy import load_file

    meta = verify_bundle(folder)
    weights: dict[str, dict[str, np.ndarray]] = {}
    log_alpha: dict[str, float] = {}
    for key, array in load_file(str(Path(folder) / meta["weights"])).items():
        if key.startswith(ALPHA_PREFIX):
            log_alpha[key[len(ALPHA_PREFIX) :]] = float(array[0])
        else:
            mid, name = key.split("/", 1)
            weights.setdefault(mid, {})[name] = array
    return weights, log_alpha, meta
