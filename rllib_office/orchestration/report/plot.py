"""Cost against real days, as a PNG: what a person looks at to compare controllers.

Each run is drawn from its own tables: the deployed daily cost (trailing mean over the run's
scoring window) as a line, the deterministic policy's evaluations as dots, both in $/yr
with the Social Game included; TOU, Flat and the oracle as horizontal lines. Each seed is a thin
line under its group's mean (a mean can stay below TOU while some seeds rise above it), with
its data cost marked (a triangle where its trailing mean stays below TOU's from then on).
"""

from __future__ import annotations

from pathlib import Path

from rllib_office.sim.kpi import annual_cost_usd


def _finish(fig, ax, baselines: dict, out_png: Path) -> Path:
    """TOU, Flat and the oracle as horizontal lines, the common axes dressing, and the PNG."""
    import matplotlib.pyplot as plt

    levels = []
    for name, ls in (("tou", "--"), ("flat", ":"), ("oracle", "-.")):
        b = baselines[name]
        levels.append(b.usd_per_year)
        # under the controllers' lines (zorder 1), so a controller deploying TOU's points stays visible on it
        ax.axhline(
            b.usd_per_year, color="0.4", ls=ls, lw=1, zorder=1, label=f"{name.upper()} ${b.usd_per_year:,.0f}/yr"
        )
    lo, hi = ax.get_ylim()
    pad = 0.03 * (max(hi, *levels) - min(lo, *levels))
    ax.set_ylim(min(lo, min(levels) - pad), max(hi, max(levels) + pad))  # every baseline inside the frame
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
    from rllib_office.orchestration.scoring import data_cost_days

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
        for t in members:  # each seed thin, its data cost marked on its own line
            seed = mean_curve([t], curve)
            if max_days is not None:
                seed = seed[seed.index <= max_days]
            y = annual_cost_usd(seed["mean"].to_numpy(), scenario)
            ax.plot(seed.index, y, "-", lw=0.6, alpha=0.45, color=f"C{i}", zorder=2)
            dc = data_cost_days(t.deployed_cost(), float(t.summary["tou_usd_per_day"]), int(t.summary["window_days"]))
            if dc is not None and len(seed) and (max_days is None or dc <= max_days):
                at = min(range(len(seed)), key=lambda k: abs(seed.index[k] - max(dc, 1)))
                ax.plot([seed.index[at]], [y[at]], "v", ms=5, color=f"C{i}", mec="k", mew=0.4, zorder=4)
        style = "-" if curve == "deployed" else "o-"
        ax.plot(c.index, mean, style, ms=2.5, lw=2, color=f"C{i}", zorder=3, label=f"{group} (n={len(members)})")
        ax.fill_between(c.index, mean - sem, mean + sem, color=f"C{i}", alpha=0.15, lw=0, zorder=2)
    what = "deployed cost, trailing mean" if curve == "deployed" else "deterministic policy, evaluated"
    source = trials[0].summary["source"]
    office = scenario.name if source == scenario.name else f"{scenario.name} (source: {source})"
    ax.set_xlabel("real (target-office) days")
    ax.set_title(f"{title}\n{what}; mean (bold) ± s.e., each seed thin, ▼ its data cost; {office}", fontsize=9)
    return _finish(fig, ax, baselines, out_png)
