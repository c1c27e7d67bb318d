"""The one exception type users see for their own mistakes.

A bad config, dataset or action is reported as a single line that names the field and what is
allowed; the CLI prints it without a traceback. Everything else is a bug and keeps its traceback.
"""

from __future__ import annotations

from typing import Any, TypeVar

M = TypeVar("M")


class ConfigError(ValueError):
    """A user's config, override, dataset or input is invalid; the message is one line."""


class RunIncomplete(RuntimeError):
    """A run or sweep stopped before its end (Ctrl-C, an errored trial): the same command, or
    `--resume` for a sweep, continues it. Nothing of it is summarized as finished."""


def format_validation_error(source: str, exc: Exception, model: type | None = None) -> str:
    """One line from a pydantic ValidationError: `source: field.path: message (got value)`.

    Given the model, an unknown field also names the fields allowed where it stood (and the
    closest one: a typo is the usual cause)."""
    errors = getattr(exc, "errors", None)
    if errors is None:
        return f"{source}: {exc}"
    parts = []
    for err in errors():
        loc = ".".join(str(p) for p in err.get("loc", ())) or "(top level)"
        msg = err.get("msg", "invalid").removeprefix("Value error, ")
        if err.get("type") == "extra_forbidden":
            msg = "unknown field" + _allowed_hint(model, err.get("loc", ()))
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
        raise ConfigError(format_validation_error(source, exc, model)) from None


def _allowed_hint(model: type | None, loc: tuple) -> str:
    """`; did you mean 'x'? allowed: a, b, c` for an unknown field at `loc` of `model`."""
    import difflib
    import typing

    from pydantic import BaseModel

    def submodel(tp: Any) -> type | None:
        if isinstance(tp, type) and issubclass(tp, BaseModel):
            return tp
        for arg in typing.get_args(tp):  # Optional[X], X | None, list[X], dict[str, X]
            if (found := submodel(arg)) is not None:
                return found
        return None

    here = model if isinstance(model, type) and issubclass(model, BaseModel) else None
    for part in loc[:-1]:
        if here is None:
            return ""
        if isinstance(part, str) and part in here.model_fields:
            here = submodel(here.model_fields[part].annotation)
        # an int index or a dict key: stay on the element's model
    if here is None or not loc:
        return ""
    allowed = sorted(here.model_fields)
    close = difflib.get_close_matches(str(loc[-1]), allowed, n=1)
    guess = f"; did you mean {close[0]!r}?" if close else ""
    return f"{guess or ';'} allowed: {', '.join(allowed)}"
