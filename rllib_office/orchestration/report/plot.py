"""Cost against real days, as a PNG: what a person looks at to compare controllers.

Each run is drawn from its own tables: the deployed daily cost (trailing mean over the run's
scoring window) as a line, the deterministic policy's evaluations as dots, both in $/yr
with the Social Game included; TOU, Flat and the oracle as horizontal lines.
"""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd

from rllib_office.sim.baselines import all_baselines
from rllib_office.sim.kpi import annual_cost_usd
from rllib_office.sim.scenario import load_scenario


def plot_runs(run_dirs: dict[str, Path], out_png: Path, title: str = "Annual cost against real days") -> Path:
    """One figure of the runs (label -> run folder), all on the same scenario."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    summaries = {label: json.loads((d / "summary.json").read_text()) for label, d in run_dirs.items()}
    first = next(iter(summaries.values()))
    exp = json.loads((next(iter(run_dirs.values())) / "experiment.json").read_text())
    scenario = load_scenario(exp["scenario"], **exp["scenario_overrides"])
    base = all_baselines(scenario)
    fig, ax = plt.subplots(figsize=(8, 4.5), dpi=120)
    for i, (label, d) in enumerate(run_dirs.items()):
        color = f"C{i}"
        days = pd.read_parquet(d / "days.parquet")
        evals = pd.read_parquet(d / "evals.parquet")
        w = summaries[label]["window_days"]
        if len(days):
            trailing = days["cost_usd"].rolling(w, min_periods=1).mean()
            ax.plot(
                days["day"], annual_cost_usd(trailing, scenario), color=color, label=f"{label}: deployed ({w}-day mean)"
            )
        if len(evals):
            ax.plot(evals["day"], annual_cost_usd(evals["cost_usd"], scenario), "o", ms=3, color=color, alpha=0.7,
                    label=f"{label}: deterministic policy")  # fmt: skip
    ax.set_xlabel("real days")
    ax.set_title(f"{title}\nscenario {scenario.name} (source: {first['source']})", fontsize=10)
    return _finish(fig, ax, base, out_png)


def _finish(fig, ax, baselines: dict, out_png: Path) -> Path:
    """TOU, Flat and the oracle as horizontal lines, the common axes dressing, and the PNG."""
    import matplotlib.pyplot as plt

    for name, ls in (("tou", "--"), ("flat", ":"), ("oracle", "-.")):
        b = baselines[name]
        ax.axhline(b.usd_per_year, color="k", ls=ls, lw=1, label=f"{name.upper()} ${b.usd_per_year:,.0f}/yr")
    ax.set_ylabel("$ per year (Social Game included)")
    ax.legend(fontsize=7, loc="upper right")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    out_png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out_png)
    plt.close(fig)
    return out_png


def plot_groups(
    trials: list, scenario, baselines: dict, out_png: Path, curve: str, title: str, max_days: int | None = None
) -> Path:
    """A sweep's figure: per group (controller and parameters), the mean over seeds of the
    deployed cost's trailing mean (`curve="deployed"`) or of the policy's evaluations
    (`"policy"`), with a band of ± one standard error; TOU, Flat and the oracle as lines.
    DAgger runs' tables begin with their planning model's data days, billed as TOU, so their
    curves come shifted right by those days (report/tables.py). `max_days`: draw the first days only."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rllib_office.orchestration.report.tables import mean_curve

    groups: dict[str, list] = {}
    for t in trials:
        groups.setdefault(t.group, []).append(t)
    fig, ax = plt.subplots(figsize=(9, 5), dpi=120)
    for i, (group, members) in enumerate(groups.items()):
        c = mean_curve(members, curve)
        if max_days is not None:
            c = c[c.index <= max_days]
        mean = annual_cost_usd(c["mean"].to_numpy(), scenario)
        sem = scenario.business_days_per_year * c["sem"].fillna(0).to_numpy()
        style = "-" if curve == "deployed" else "o-"
        ax.plot(c.index, mean, style, ms=2.5, color=f"C{i}", label=f"{group} (n={len(members)})")
        ax.fill_between(c.index, mean - sem, mean + sem, color=f"C{i}", alpha=0.2, lw=0)
    what = "deployed cost, trailing mean" if curve == "deployed" else "deterministic policy, evaluated"
    first = trials[0].summary
    ax.set_xlabel("real (target-office) days")
    ax.set_title(f"{title}\n{what}; mean ± s.e. over seeds; {scenario.name} (source: {first['source']})", fontsize=9)
    return _finish(fig, ax, baselines, out_png)
