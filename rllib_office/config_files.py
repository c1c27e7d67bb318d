"""Reading the suite's YAML config files: `extends:` inheritance and `--set a.b=value` overrides.

Every kind of config (scenario, dataset, experiment, sweep) is read here. A smoke config names
the full config it shortens (`extends: online_sac.yaml`) and restates only what differs, so
every parameter has one home.
"""

from __future__ import annotations

import copy
from pathlib import Path
from typing import Any

import yaml

from rllib_office.errors import ConfigError


def deep_merge(base: dict[str, Any], top: dict[str, Any]) -> dict[str, Any]:
    """`top` over `base`, merging nested mappings key by key."""
    out = copy.deepcopy(base)
    for key, value in top.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = deep_merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def read_config(path: str | Path, _seen: tuple[Path, ...] = ()) -> dict[str, Any]:
    """A YAML mapping with its `extends:` chain resolved (paths relative to the file)."""
    path = Path(path).resolve()
    if not path.exists():
        raise ConfigError(f"config: file {str(path)!r} does not exist")
    if path in _seen:
        raise ConfigError(f"config: {path}: `extends` forms a cycle")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise ConfigError(f"config: {path}: not valid YAML ({str(exc).splitlines()[0]})") from None
    if not isinstance(data, dict):
        raise ConfigError(f"config: {path}: expected a mapping at the top level")
    parent = data.pop("extends", None)
    if parent is None:
        return data
    return deep_merge(read_config(path.parent / parent, (*_seen, path)), data)


def parse_sets(items: list[str]) -> dict[str, Any]:
    """`["a.b=1", "c=[1, 2]"]` -> a nested mapping; values are parsed as YAML."""
    out: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise ConfigError(f"--set: expected KEY=VALUE (got {item!r})")
        key, raw = item.split("=", 1)
        node = out
        parts = key.strip().split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = yaml.safe_load(raw)
    return out
