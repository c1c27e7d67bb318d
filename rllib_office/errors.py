"""The one exception type users see for their own mistakes.

A bad config, dataset or action is reported as a single line that names the field and what is
allowed; the CLI prints it without a traceback. Everything else is a bug and keeps its traceback.
"""

from __future__ import annotations

from typing import Any, TypeVar

M = TypeVar("M")


class ConfigError(ValueError):
    """A user's config, override, dataset or input is invalid; the message is one line."""


def format_validation_error(source: str, exc: Exception) -> str:
    """One line from a pydantic ValidationError: `source: field.path: message (got value)`."""
    errors = getattr(exc, "errors", None)
    if errors is None:
        return f"{source}: {exc}"
    parts = []
    for err in errors():
        loc = ".".join(str(p) for p in err.get("loc", ())) or "(top level)"
        msg = err.get("msg", "invalid").removeprefix("Value error, ")
        if err.get("type") == "extra_forbidden":
            msg = "unknown field"
        got = err.get("input")
        quiet = err.get("type") in ("extra_forbidden", "missing", "value_error")
        shown = "" if quiet else f" (got {got!r})"
        parts.append(f"{loc}: {msg}{shown}")
    return f"{source}: " + "; ".join(parts)


def validated(model: type[M], data: Any, source: str) -> M:
    """`model.model_validate(data)`, a pydantic error turned into one ConfigError line."""
    from pydantic import ValidationError

    try:
        return model.model_validate(data)  # type: ignore[attr-defined]
    except ValidationError as exc:
        raise ConfigError(format_validation_error(source, exc)) from None
