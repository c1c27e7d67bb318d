"""`rllib-office ls DIR`: a sweep's or a `train` run's trials by label, seed and score, then
Tune's trial listing (`tune ls`) of the same folder.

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


def scores_table(path: Path) -> str | None:
    """The finished trials of a sweep folder (or a `train` run folder) by label and seed with
    their scores, from their trial.json and summary.json; None for a folder the suite did not
    write (a plain Tune experiment)."""
    import json

    path = path.expanduser().resolve()
    if (path / "summary.json").exists():
        summaries = [json.loads((path / "summary.json").read_text())]
    elif (path / "sweep.json").exists():
        summaries = [json.loads(f.read_text()) for f in sorted(path.glob("*/summary.json"))]
    else:
        return None
    head = f"{'controller':<52}{'seed':>5}{'real days':>11}{'data cost':>11}{'$/yr':>9}"
    lines = [head, "-" * len(head)]
    for s in summaries:
        name = s.get("group") or s.get("label") or s["name"]
        name = name if len(name) <= 50 else name[:49] + "…"
        dc = s.get("data_cost_days")
        dc_text = "never" if dc is None and "final_usd_per_year" in s else ("" if dc is None else f"{dc:,}")
        usd = f"{s['final_usd_per_year']:,.0f}" if "final_usd_per_year" in s else ""
        lines.append(f"{name:<52}{s['seed']:>5}{s['real_days']:>11,}{dc_text:>11}{usd:>9}")
    if len(lines) == 2:
        lines.append("(no finished trial yet)")
    lines.append("data cost: real days until the trailing mean stayed below TOU's; $/yr: the last window's")
    return "\n".join(lines) + "\n"


def list_trials(path: Path) -> None:
    """Print the trials in `path` by label and seed with their scores (a sweep or run folder),
    then `tune ls`'s table of them."""
    import click
    from ray.tune.cli.commands import list_trials as tune_list_trials

    table = scores_table(path)
    try:
        folder = tune_experiment_dir(path)
    except ConfigError:
        if table is None:
            raise
        click.echo(table)  # kept tables (rllib-office export): no Tune state, the scores only
        return
    if table is not None:
        click.echo(table)
    try:
        tune_list_trials(str(folder))
    except click.ClickException as exc:
        raise ConfigError(f"ls: {folder}: {exc.message}") from None
