"""The `rllib-office` command: one short function per subcommand, each calling library code.

A user's mistake (bad config, bad dataset, bad field) is one line on stderr and exit code 2;
anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

import functools
import json
import sys
from collections.abc import Callable
from typing import Any

import typer

from rllib_office.errors import ConfigError

app = typer.Typer(add_completion=False, no_args_is_help=True, help=__doc__.splitlines()[0])
bench_app = typer.Typer(no_args_is_help=True, help="Benchmarks that print figures (never timed tests).")
app.add_typer(bench_app, name="bench")


def user_errors(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Turn a ConfigError into one line on stderr and exit code 2."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except ConfigError as exc:
            typer.echo(f"rllib-office: error: {exc}", err=True)
            raise typer.Exit(2) from None

    return wrapper


@app.command()
@user_errors
def baselines(
    scenario: list[str] = typer.Option(["paper"], "--scenario", "-s", help="Scenario name or YAML path."),
    as_json: bool = typer.Option(False, "--json", help="Print a JSON object instead of a table."),
) -> None:
    """TOU, Flat and Oracle: $/day, $/yr (Social Game included), kWh/day, kg CO2/yr."""
    from rllib_office.orchestration.tables import baselines_table
    from rllib_office.sim.baselines import all_baselines
    from rllib_office.sim.scenario import load_scenario

    scenarios = [load_scenario(name) for name in scenario]
    results = {s.name: (s, all_baselines(s)) for s in scenarios}
    if as_json:
        out = {n: {k: v.as_dict() for k, v in r.items()} for n, (_, r) in results.items()}
        typer.echo(json.dumps(out[scenarios[0].name] if len(scenarios) == 1 else out, indent=2))
        return
    for s, r in results.values():
        typer.echo(baselines_table(s, r))


@app.command()
@user_errors
def quickstart() -> None:
    """The README's main job: the baselines of both shipped scenarios (grows into the end-to-end run)."""
    baselines(scenario=["paper", "officelearn-2021"], as_json=False)


# -- dataset commands (rllib_office.data) ---------------------------------------------------------

# -- training commands (rllib_office.rl) ----------------------------------------------------------


@bench_app.command("env")
@user_errors
def bench_env_cmd(
    days: int = typer.Option(50_000, min=1000, help="Steps per scenario."),
    as_json: bool = typer.Option(False, "--json"),
) -> None:
    """Days per second of env.step for the 500-person `paper` office and `officelearn-2021`."""
    from rllib_office.orchestration.bench_env import bench_env

    results = [bench_env(name, days) for name in ("paper", "officelearn-2021")]
    if as_json:
        typer.echo(
            json.dumps({r.scenario: {"people": r.people, "days_per_s": r.days_per_s} for r in results})
        )
        return
    for r in results:
        typer.echo(f"{r.scenario:<18} {r.people:>4} people  {r.days_per_s:>10,.0f} days/s  ({r.days} days)")


def main() -> None:
    app(prog_name="rllib-office")


if __name__ == "__main__":
    sys.exit(main())
