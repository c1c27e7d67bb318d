"""Reading the suite's YAML config files: `extends:` inheritance and `--set a.b=value` overrides.

Every kind of config (scenario, dataset, experiment, sweep) is read here. A smoke config names
the full config it shortens (`extends: online_sac.yaml`) and restates only what differs, so
every parameter has one home.
"""

from __future__ import annotations

import copy
import difflib
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ConfigDict

from rllib_office.errors import ConfigError

YAML_SUFFIXES = (".yaml", ".yml")


class ConfigModel(BaseModel):
    """The base of every config schema: a typo'd field is an error (extra="forbid"), and a
    validated config cannot change after the edge (frozen=True)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    def __setstate__(self, state: dict[Any, Any]) -> None:
        """A config pickled before one of its fields existed (in a checkpoint, an advisor's state)
        gets that field's default: a new field's default is what the code did before it (each says
        so). A required field it lacks stays missing: that state is not this code's to read."""
        super().__setstate__(state)
        for name, field in type(self).model_fields.items():
            if name not in self.__dict__ and not field.is_required():
                self.__dict__[name] = field.get_default(call_default_factory=True, validated_data=self.__dict__)


def config_path(name: str | Path, folder: Path, kind: str, noun: str = "name", base: Path | None = None) -> Path:
    """The one rule by which every kind of config is found: a name ending in .yaml/.yml is a
    file (relative to `base` when given, else to the working directory); anything else is a
    shipped config in `folder`. A missing file or an unknown name fails in one line that says
    which exist."""
    path = Path(name)
    if path.suffix in YAML_SUFFIXES:
        path = base / path if base is not None and not path.is_absolute() else path
        if not path.exists():
            raise ConfigError(f"{kind}: file {str(path)!r} does not exist")
        return path.resolve()
    shipped = folder / f"{name}.yaml"
    if not shipped.exists():
        hint = _suggest(name, folder)
        raise ConfigError(f"{kind}: unknown {noun} {str(name)!r} ({shipped.name} does not exist); {hint}")
    return shipped


def _suggest(name: str | Path, folder: Path) -> str:
    """What to say after an unknown name: the close shipped names when there are some (a
    typo), else every one (a newcomer finding out what exists)."""
    names = sorted(p.stem for p in folder.glob("*.yaml"))
    close = difflib.get_close_matches(str(name), names, n=3, cutoff=0.75)
    if close:
        return "did you mean " + " or ".join(repr(c) for c in close) + f"? (all {len(names)} in {folder.name}/)"
    return "available: " + ", ".join(names)


def nested(dotted: dict[str, Any]) -> dict[str, Any]:
    """`{"sac.actor_lr": 1e-4}` -> `{"sac": {"actor_lr": 1e-4}}`: the one dotted-key rule of
    `--set`, sweep grids and sampled dimensions."""
    out: dict[str, Any] = {}
    for key, value in dotted.items():
        node = out
        parts = key.strip().split(".")
        for part in parts[:-1]:
            node = node.setdefault(part, {})
        node[parts[-1]] = value
    return out


# libyaml's safe loader where PyYAML has it (the same documents, about 10x faster: a scenario is
# read on every advice), else the pure-Python one.
SAFE_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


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
        data = yaml.load(path.read_text(), Loader=SAFE_LOADER) or {}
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
    dotted: dict[str, Any] = {}
    for item in items:
        if "=" not in item:
            raise ConfigError(f"--set: expected KEY=VALUE (got {item!r})")
        key, raw = item.split("=", 1)
        dotted[key] = yaml.safe_load(raw)
    return nested(dotted)
