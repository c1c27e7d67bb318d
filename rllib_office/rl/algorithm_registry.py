"""The algorithms a SAC-protocol experiment may name (`algorithm:`): a name -> class registry.

The suite's own (`BUILTIN`) are RLlib's SAC, CQL, TQC, IQL, MARWIL and BC, and Cal-QL on RLlib's
CQL (rllib_office.rl.offline_algorithms). Another package adds its own RLlib algorithm with
`register_algorithm`, from a module named as an entry point of the group
`rllib_office.algorithms` (imported at the first lookup of a name not yet registered, in the
driver and in every Ray worker that builds the algorithm, as the dataset behaviours are): a
config never names a class by its dotted path. docs/offline_algorithms.md has a worked example.

This module imports no RLlib: the experiment schema checks a name, its parts and its options
here before Ray starts; the classes are looked up when a trial builds its algorithm.
"""

from __future__ import annotations

from dataclasses import dataclass
from importlib.metadata import entry_points
from typing import Any, Literal

from pydantic import BaseModel

ENTRY_POINT_GROUP = "rllib_office.algorithms"

# Which of the experiment's `sac` fields an algorithm reads (rllib_office.rl.offline_algorithms
# maps them to RLlib's names): SAC's family all of them; IQL the networks, the actor's and the
# critics' lr, gamma, tau, twin_q and the batch; MARWIL's (BC's) the networks, the actor's lr
# (its one lr), gamma and the batch.
Family = Literal["sac", "iql", "marwil"]


@dataclass(frozen=True)
class AlgorithmTraits:
    """What the schema checks of an algorithm before Ray starts."""

    family: Family
    # The networks it learns (an `init_from` run must have the same to pass its weights on).
    networks: str
    offline_only: bool = False  # learns from a dataset only (no online kinds)
    # The experiment section of its options (`cql:`), for the suite's own; None: `algorithm_options`.
    section: str | None = None


BUILTIN: dict[str, AlgorithmTraits] = {
    "sac": AlgorithmTraits("sac", networks="sac"),
    "cql": AlgorithmTraits("sac", networks="sac", section="cql"),  # SAC's networks: weights pass both ways
    "cal_ql": AlgorithmTraits("sac", networks="sac", section="cql"),
    "tqc": AlgorithmTraits("sac", networks="tqc", section="tqc"),
    "iql": AlgorithmTraits("iql", networks="iql", section="iql"),
    "marwil": AlgorithmTraits("marwil", networks="marwil", offline_only=True, section="marwil"),
    "bc": AlgorithmTraits("marwil", networks="bc", offline_only=True, section="bc"),
}
SECTIONS: tuple[str, ...] = tuple(sorted({t.section for t in BUILTIN.values() if t.section}))


@dataclass(frozen=True)
class RegisteredAlgorithm:
    """A package's algorithm: its config class (a `rllib_office.rl.protocol.ProtocolConfig`
    subclass, an RLlib AlgorithmConfig), what the schema checks, and the model of its options."""

    config_class: type
    traits: AlgorithmTraits
    options: type[BaseModel] | None = None


_REGISTRY: dict[str, RegisteredAlgorithm] = {}


def register_algorithm(
    name: str,
    config_class: type,
    *,
    family: Family = "sac",
    networks: str | None = None,
    offline_only: bool = False,
    options: type[BaseModel] | None = None,
    replace: bool = False,
) -> None:
    """Make `config_class` available as `algorithm: NAME` in SAC-protocol experiments.

    `config_class` is an AlgorithmConfig with the suite's protocol (bases `ProtocolConfig` and an
    RLlib config, or a subclass of one of the suite's, e.g. `OfficeSACConfig`); `family` says which
    `sac` fields it takes (AlgorithmTraits); `networks` names the weights it can start from
    (`init_from`; default: its own name); `options`, the pydantic model of the experiment's
    `algorithm_options` (passed to `config.training(**options)`; None: it takes none).
    """
    if name in BUILTIN:
        raise ValueError(f"algorithm {name!r} is the suite's own; pick another name")
    if name in _REGISTRY and not replace and _REGISTRY[name].config_class is not config_class:
        raise ValueError(f"algorithm {name!r} is already registered; pass replace=True to change it")
    traits = AlgorithmTraits(family, networks=networks or name, offline_only=offline_only)
    _REGISTRY[name] = RegisteredAlgorithm(config_class, traits, options)


def _load_entry_points(name: str | None = None) -> None:
    """Import the modules that register algorithms (`name`'s alone, or all): each registers itself."""
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        if ep.name not in _REGISTRY and (name is None or ep.name == name):
            ep.load()


def available_algorithms() -> list[str]:
    _load_entry_points()
    return [*BUILTIN, *sorted(_REGISTRY)]


def registered(name: str) -> RegisteredAlgorithm | None:
    """A package's algorithm (its entry point imported first if need be); None for the suite's own.
    A ValueError (one line in config validation) names the ones there are otherwise."""
    if name in BUILTIN:
        return None
    if name not in _REGISTRY:
        _load_entry_points(name)
    if name not in _REGISTRY:
        raise ValueError(f"unknown algorithm {name!r}; available: {', '.join(available_algorithms())}")
    return _REGISTRY[name]


def traits(name: str) -> AlgorithmTraits:
    """What the schema checks of `name` (a ValueError naming the available ones if unknown)."""
    found = registered(name)
    return BUILTIN[name] if found is None else found.traits


def check_options(name: str, options: dict[str, Any]) -> dict[str, Any]:
    """A package algorithm's `algorithm_options`, validated by its model (defaults filled in)."""
    found = registered(name)
    model = None if found is None else found.options
    if model is None:
        if options:
            raise ValueError(f"algorithm {name!r} takes no algorithm_options (got {', '.join(sorted(options))})")
        return {}
    return model.model_validate(options).model_dump()
