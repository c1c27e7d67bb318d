"""Behaviour policies: who chose the actions of a dataset's days.

A behaviour is a function of one environment variant that returns the actions of its days,
`(days, 10)` float32 in the action space. It never computes rewards: the generator passes the
actions through `Office.evaluate` (the one place rewards are computed), so every behaviour's
rewards are the environment's by construction. Behaviours live in a small name -> function
registry; `random` ships here, and other packages add theirs with `register_behaviour`
(`sac`, the actions of a SAC run training in the variant, lives in
`rllib_office.orchestration.training.sac_behaviour`). Other packages name theirs as entry points of the
group `rllib_office.behaviours` (a module that calls `register_behaviour` when imported): they
are imported at the first lookup of a name not yet registered, so this package never imports
them (the `sac` behaviour needs Ray and the suite's SAC; this module does not).

The function runs inside a Ray task, so it must be importable (a module-level function) for Ray
to ship it to the workers.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from importlib.metadata import entry_points
from typing import Any

import numpy as np
from pydantic import BaseModel, ValidationError

from rllib_office.errors import format_validation_error
from rllib_office.sim.env import OfficeEnv


@dataclass(frozen=True)
class BehaviourContext:
    """What a behaviour sees of one environment variant."""

    env: OfficeEnv  # the variant, fresh; a learning behaviour may step it
    variant: int  # its index in metadata.json's `variants` (for a behaviour's own logs)
    days: int  # how many actions to return
    rng: np.random.Generator  # the variant's own stream (SeedSequence-derived): the only randomness
    options: dict[str, Any] = field(default_factory=dict)  # the config's `behaviour.options`


BehaviourFn = Callable[[BehaviourContext], np.ndarray]

_REGISTRY: dict[str, tuple[BehaviourFn, type[BaseModel] | None]] = {}
ENTRY_POINT_GROUP = "rllib_office.behaviours"


def _load_entry_points(name: str | None = None) -> None:
    """Import the modules that register behaviours (`name`'s alone, or all): each registers itself."""
    for ep in entry_points(group=ENTRY_POINT_GROUP):
        if ep.name not in _REGISTRY and (name is None or ep.name == name):
            ep.load()


def register_behaviour(
    name: str, fn: BehaviourFn, options: type[BaseModel] | None = None, *, replace: bool = False
) -> None:
    """Make `fn` available as `behaviour: {name: NAME, options: {...}}` in dataset configs.

    `options` is the pydantic model the config's options must satisfy (checked when the config
    is loaded, before any work starts); None means the behaviour takes no options.
    """
    if name in _REGISTRY and not replace and _REGISTRY[name][0] is not fn:
        raise ValueError(f"behaviour {name!r} is already registered; pass replace=True to change it")
    _REGISTRY[name] = (fn, options)


def available_behaviours() -> list[str]:
    _load_entry_points()
    return sorted(_REGISTRY)


def get_behaviour(name: str) -> BehaviourFn:
    """The registered function; a ValueError (shown as one line by config validation) otherwise."""
    if name not in _REGISTRY:
        _load_entry_points(name)
    if name in _REGISTRY:
        return _REGISTRY[name][0]
    available = ", ".join(available_behaviours())
    raise ValueError(f"unknown behaviour {name!r}; available: {available}")


def check_options(name: str, options: dict[str, Any]) -> dict[str, Any]:
    """The options validated by the behaviour's model (defaults filled in), as a plain dict."""
    get_behaviour(name)
    model = _REGISTRY[name][1]
    if model is None:
        if options:
            raise ValueError(f"behaviour {name!r} takes no options (got {', '.join(sorted(options))})")
        return {}
    try:
        return model.model_validate(options).model_dump()
    except ValidationError as exc:
        raise ValueError(format_validation_error(f"behaviour {name!r} options", exc)) from None


def random_behaviour(ctx: BehaviourContext) -> np.ndarray:
    """Uniform actions over the action space (the paper does not say which behaviour policy made its
    768,000 transitions; uniform random is this suite's default, `sac` the other choice)."""
    space = ctx.env.action_space
    return ctx.rng.uniform(space.low, space.high, (ctx.days, *space.shape)).astype(space.dtype)


register_behaviour("random", random_behaviour)
