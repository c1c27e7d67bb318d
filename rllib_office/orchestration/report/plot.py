"""Cost against real days, as a PNG: what a person looks at to compare controllers.

Each run is drawn from its own tables: the deployed daily cost (trailing mean over the run's
scoring window) as a line, the deterministic policy's evaluations as dots, both in $/yr
with the Social Game included; TOU, Flat and the oracle as horizontal lines.
"""

from __future__ import annotations

from pathlib import Path

from rllib_office.sim.kpi import annual_cost_usd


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
