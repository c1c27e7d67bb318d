"""`rllib-office ls DIR`: Tune's trial listing (`tune ls`) for a sweep or a `train` run folder.

`tune ls` hands its path to pyarrow's filesystem, which takes only absolute paths or URIs, so
`tune ls results/quickstart/sweep` fails; this resolves the path first, and finds the Tune
experiment folder inside a `train` run folder (`DIR/tune/NAME`).
"""

from __future__ import annotations

from pathlib import Path

from rllib_office.errors import ConfigError

STATE_GLOB = "experiment_state-*.json"  # what makes a folder a Tune experiment folder


def tune_experiment_dir(path: Path) -> Path:
    """The Tune experiment folder at or inside `path` (a sweep, a run folder, Tune's own)."""
    path = path.expanduser().resolve()
    if not path.is_dir():
        raise ConfigError(f"ls: {str(path)!r} is not a folder")
    if any(path.glob(STATE_GLOB)):
        return path
    inside = sorted(p.parent for p in path.glob(f"tune/*/{STATE_GLOB}"))  # a `train` run folder
    if len(inside) == 1:
        return inside[0]
    raise ConfigError(f"ls: {str(path)!r} holds no Tune experiment (a sweep's --out or a train run's --out)")


def list_trials(path: Path) -> None:
    """Print `tune ls`'s table of the trials in `path`."""
    import click
    from ray.tune.cli.commands import list_trials as tune_list_trials

    folder = tune_experiment_dir(path)
    try:
        tune_list_trials(str(folder))
    except click.ClickException as exc:
        raise ConfigError(f"ls: {folder}: {exc.message}") from None
