"""`rllib-office report EXPERIMENT_DIR`: a sweep's (or one run's) figures as PNGs and a Markdown table.

A `train` run folder (or one trial's folder of a sweep) is read as a sweep of one trial.
Reads every finished trial of the sweep folder (its `trial.json`, `summary.json` and tables),
groups trials by controller and parameters (seeds are the samples), and writes under
`EXPERIMENT_DIR/report/`:

    cost_vs_real_days.png      deployed cost (trailing mean), mean ± standard error over seeds
    policy_vs_real_days.png    the deterministic policy's evaluations, mean ± standard error
    cost_first_1000_days.png   the deployed cost over the first 1,000 real days (the cost of learning)
    results.md                 the figures of `report/tables.py`, beside the paper's reported ones
    results.json               the same figures, as numbers, with the scenario, its source,
                               the baselines and the window (`groups`: group -> figures)

A sweep over several offices (`grid: scenario: [...]`, e.g. harder_offices) gets a table per
office in results.md (results.json keyed by office) and the PNGs per office
(`cost_vs_real_days_OFFICE.png`), each against that office's own TOU, Flat and oracle.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any, Literal

import numpy as np
import pandas as pd
import yaml
from pydantic import Field, model_validator

from rllib_office.config_files import ConfigModel
from rllib_office.errors import ConfigError, validated
from rllib_office.orchestration.config.experiment import Kind
from rllib_office.orchestration.config.sweep import Sweep
from rllib_office.orchestration.report.tables import COST_AT_DAYS, REGRET_AT_DAYS, Trial, group_figures
from rllib_office.orchestration.report.text import (
    dip_markdown,
    group_lines,
    paper_against_run_markdown,
    seed_data_costs,
    seed_dips,
    shows_markdown,
)
from rllib_office.paths import CONFIG_DIR

PAPER_FILE = CONFIG_DIR / "paper_reported.yaml"
REPORT_DIR = "report"
FIRST_DAYS = 1000  # the figure of the first days: where black-box controllers and SAC part
COLUMNS = [  # figure key, header, format
    ("data_cost_days", "data cost (real days)", ",.0f"),
    *[(f"usd_per_year_at_{d}", f"$/yr at {d:,} days", ",.0f") for d in COST_AT_DAYS],
    ("converged_usd_per_year", "converged $/yr", ",.0f"),
    ("regret_usd_per_year", "regret to oracle $/yr", ",.0f"),
    *[(f"cumulative_regret_usd_at_{d}", f"regret $ over {d:,} days", ",.0f") for d in REGRET_AT_DAYS],
    ("cumulative_regret_usd", "cumulative regret $", ",.0f"),
    ("co2_kg_per_year", "kg CO2/yr", ",.0f"),
    ("real_days", "real days", ",.0f"),
    ("simulated_days", "simulated days", ",.0f"),
    ("planning_days", "planning-model days", ",.0f"),
    ("wall_time_s", "wall time (s)", ",.0f"),
]


def load_trials(exp_dir: Path) -> tuple[list[Trial], Sweep]:
    """Every finished trial of a sweep folder, and the sweep's saved config (sweep.json)."""
    from rllib_office.orchestration.training.sweep import SWEEP_FILE, TRIAL_FILE
    from rllib_office.orchestration.training.trial import SweepConstants

    if not (exp_dir / SWEEP_FILE).exists():
        if is_run_folder(exp_dir):
            return _run_as_trials(exp_dir)
        raise ConfigError(
            f"report: {str(exp_dir)!r} is neither a sweep folder (no {SWEEP_FILE}) nor a finished run folder "
            "(no summary.json); give `rllib-office sweep --out` or `rllib-office train --out`"
        )
    trials = []
    for info_file in sorted(exp_dir.glob(f"*/{TRIAL_FILE}")):
        d = info_file.parent
        info = json.loads(info_file.read_text())
        summary = json.loads((d / "summary.json").read_text())
        days, evals = pd.read_parquet(d / "days.parquet"), pd.read_parquet(d / "evals.parquet")
        trials.append(Trial(group=info["group"], kind=summary["kind"], summary=summary, days=days, evals=evals))
    if not trials:
        raise ConfigError(f"report: {str(exp_dir)!r} has no finished trial yet")
    return trials, SweepConstants.model_validate_json((exp_dir / SWEEP_FILE).read_text()).resolved.sweep


def is_run_folder(folder: Path) -> bool:
    """A finished `train` run folder (or one trial's folder of a sweep): its summary and tables."""
    return all((folder / f).exists() for f in ("summary.json", "days.parquet", "evals.parquet", "experiment.json"))


def _run_as_trials(run_dir: Path) -> tuple[list[Trial], Sweep]:
    """One run folder read as a sweep of one trial, so the report's tables and figures are the same."""
    summary = json.loads((run_dir / "summary.json").read_text())
    group = summary.get("group") or summary.get("label") or summary["name"]
    days, evals = pd.read_parquet(run_dir / "days.parquet"), pd.read_parquet(run_dir / "evals.parquet")
    trial = Trial(group=group, kind=summary["kind"], summary=summary, days=days, evals=evals)
    return [trial], Sweep(name=summary["name"], experiments=[summary["name"]], max_concurrent_trials=1)


class PaperQuote(ConfigModel):
    """One sentence of the paper: its words, where it says them, and the suite's reading of it."""

    text: str = Field(min_length=1, description="the paper's words, as it writes them (no quotation marks)")
    where: str = Field(min_length=1, description="its section and paragraph")
    reading: str = Field("", description="how the suite reads it, where it interprets: the suite's, not the paper's")

    def markdown(self) -> str:
        said = f'"{" ".join(self.text.split())}"'
        reading = f"; the suite's reading: {' '.join(self.reading.split())}" if self.reading else ""
        return f"{said} ({self.where}{reading})"


class PaperFigures(ConfigModel):
    """What the paper reports of one controller or baseline: its figures and the sentences they
    come from (a figure read off a plot says so in `read_off`)."""

    data_cost_days: int | None = None
    savings_usd_per_day: float | None = None
    converged_usd_per_year: float | None = None
    usd_per_day: float | None = None
    quotes: list[PaperQuote] = []
    read_off: str = Field("", description="the plot a figure is read off, where the text gives none")
    reading: str = Field("", description="the suite's reading of a figure read off a plot")
    note: str = ""

    @model_validator(mode="after")
    def _sourced(self) -> PaperFigures:
        if not self.quotes and not self.read_off:
            raise ValueError("give the paper's sentences (quotes) or the plot a figure is read off (read_off)")
        return self


class PaperReported(ConfigModel):
    """tune_configs/paper_reported.yaml: the paper's source, baselines and sections of figures."""

    source: str
    baselines: dict[Literal["tou", "flat", "oracle"], PaperFigures]
    sections: dict[str, dict[Kind, PaperFigures]]


def paper_reported() -> PaperReported:
    """tune_configs/paper_reported.yaml, validated (an unknown field is an error)."""
    return validated(PaperReported, yaml.safe_load(PAPER_FILE.read_text()), str(PAPER_FILE))


def paper_figures(section: str) -> tuple[str, dict[str, PaperFigures], dict[str, PaperFigures]]:
    """The paper's reported figures (tune_configs/paper_reported.yaml): its source, kind ->
    figures of the section, and baseline -> figures (none when the section is not the paper's)."""
    data = paper_reported()
    figures = data.sections.get(section, {})
    return " ".join(data.source.split()), figures, data.baselines if figures else {}


def _paper_text(fig: PaperFigures | None) -> str:
    if fig is None:
        return ""
    parts = []
    if fig.data_cost_days is not None:
        parts.append(f"data cost ≈ {fig.data_cost_days:,} days")
    if fig.converged_usd_per_year is not None:
        parts.append(f"converged ≈ ${fig.converged_usd_per_year:,.0f}/yr")
    if fig.savings_usd_per_day is not None:
        parts.append(f"saves ≈ ${fig.savings_usd_per_day:g}/day (against Flat: the suite's reading)")
    parts += [q.markdown() for q in fig.quotes]
    if fig.note:
        parts.append(" ".join(fig.note.split()))
    return "; ".join(parts)


def results_markdown(trials: list[Trial], sweep: Sweep, figures: dict[str, Any], baselines: dict) -> str:
    """The table of results.md: one row per group, the baselines, the paper's figures beside."""
    s = trials[0].summary
    source, paper, paper_baselines = paper_figures(sweep.paper)
    kinds = {t.group: t.kind for t in trials}
    seeds = {g: sum(1 for t in trials if t.group == g) for g in figures}
    lines = [
        f"# {sweep.name}: results",
        "",
        f"Scenario `{s['scenario']}` (source: {s['source']}). Mean ± standard error over seeds, from each "
        f"trial's days.parquet; trailing window {s['window_days']} days; $/yr = business days x $/day + "
        "the Social Game's yearly cost (not for Flat). Data cost: real days until the trailing mean deployed "
        "cost falls below TOU's and stays below; DAgger's tables begin with its planning model's data days, "
        "billed as TOU.",
        "",
        "| controller | seeds | " + " | ".join(h for _, h, _ in COLUMNS) + " | the paper reports |",
        "|---|---:|" + "---:|" * len(COLUMNS) + "---|",
    ]
    for group, stats in figures.items():
        cells = [stats[k].text(fmt, "never" if k == "data_cost_days" else "") for k, _, fmt in COLUMNS]
        said = _paper_text(paper.get(kinds[group]))
        lines.append(f"| {group} | {seeds[group]} | " + " | ".join(cells) + f" | {said} |")
    for name, b in baselines.items():
        cells = {"converged_usd_per_year": f"{b.usd_per_year:,.0f}", "co2_kg_per_year": f"{b.co2_kg_per_year:,.0f}"}
        lines.append(f"| {name.upper()} | | " + " | ".join(cells.get(k, "") for k, _, _ in COLUMNS) + " | |")
    lines += _baseline_notes(baselines)
    lines += savings_markdown(figures, baselines, kinds, paper, paper_baselines)
    lines += data_days_markdown(trials)
    lines += restores_markdown(trials)
    if paper:
        said = (
            f"The paper's figures: {source}, quoted from its text in tune_configs/paper_reported.yaml, each "
            "sentence with its section; where the suite reads a sentence, the reading is marked as the suite's."
        )
    else:
        said = (
            f"The paper ({source}) reports no figure for this sweep: tune_configs/paper_reported.yaml has no "
            f"section `{sweep.paper}`."
        )
    lines += ["", said]
    return "\n".join(lines) + "\n"


def savings_markdown(
    figures: dict[str, Any],
    baselines: dict,
    kinds: dict[str, str],
    paper: dict[str, PaperFigures],
    paper_baselines: dict[str, PaperFigures],
) -> list[str]:
    """Savings against Flat (no Social Game, workers at baseline), the suite's framing: $/day,
    kWh/day and kg CO2/yr saved, for TOU, each converged controller and the oracle, with the
    paper's savings a day beside and, where the paper's figures are set beside, how its Flat
    differs from this office's (`flat_note`)."""
    flat = baselines["flat"]
    note = flat_note(flat.usd_per_day, paper_baselines.get("flat"))
    lines = [
        "",
        "## Savings against Flat (converged: the last window's mean)",
        "",
        *([note, ""] if note else []),
        "| controller | $/day | saved $/day | kWh/day | saved kWh/day | saved kg CO2/yr | the paper: saved $/day |",
        "|---|---:|---:|---:|---:|---:|---:|",
    ]

    def row(name: str, usd: float, kwh: float, co2: float, fig: PaperFigures | None) -> str:
        saved = f"{flat.usd_per_day - usd:,.2f} | {kwh:,.1f} | {flat.kwh_per_day - kwh:,.1f} | "
        said = f"{fig.savings_usd_per_day:g}" if fig is not None and fig.savings_usd_per_day is not None else ""
        return f"| {name} | {usd:,.2f} | {saved}{flat.co2_kg_per_year - co2:,.0f} | {said} |"

    for name in ("tou", "oracle"):
        b = baselines[name]
        lines.append(row(name.upper(), b.usd_per_day, b.kwh_per_day, b.co2_kg_per_year, paper_baselines.get(name)))
    for group, stats in figures.items():
        usd, kwh, co2 = (stats[k].mean for k in ("converged_usd_per_day", "converged_kwh_per_day", "co2_kg_per_year"))
        if usd is not None:
            lines.append(row(group, usd, kwh, co2, paper.get(kinds[group])))
    lines.append(f"| FLAT | {flat.usd_per_day:,.2f} | 0 | {flat.kwh_per_day:,.1f} | 0 | 0 | |")
    return lines


def flat_note(flat_usd_per_day: float, paper_flat: PaperFigures | None) -> str:
    """Why "saved against Flat" here is not like for like with the paper's savings: the framing
    is the suite's, and the paper's Flat (read off its plots) is not this office's."""
    if paper_flat is None or paper_flat.usd_per_day is None:
        return ""
    gap = flat_usd_per_day - paper_flat.usd_per_day
    reading = f"; {' '.join(paper_flat.reading.split())}" if paper_flat.reading else ""
    return (
        "Saved against Flat is the suite's framing, not the paper's: the paper gives its savings a day without "
        f"saying against what. The paper's Flat is about ${paper_flat.usd_per_day:g}/day, read off "
        f"{' '.join(paper_flat.read_off.split())}{reading}. Flat here costs ${flat_usd_per_day:,.2f}/day, so "
        f"each saved $/day here is ${abs(gap):,.2f} {'more' if gap >= 0 else 'less'} than it would be against "
        "the paper's Flat at the same cost: the $/day column is the like-for-like one."
    )


def data_days_markdown(trials: list[Trial]) -> list[str]:
    """DAgger's model-data days: billed as TOU in the tables (the paper's assumption), and what
    their random points really cost (summary.json's `data_days_account`)."""
    per: dict[str, list[dict[str, float]]] = {}
    for t in trials:
        if "data_days_account" in t.summary:
            per.setdefault(t.group, []).append(t.summary["data_days_account"])
    if not per:
        return []
    lines = [
        "",
        "## DAgger's planning-model data days: billed as TOU, and what they really cost",
        "",
        "| controller | data days | billed as TOU $ | billed $/yr | at their random points' cost $ | real $/yr |",
        "|---|---:|---:|---:|---:|---:|",
    ]
    for group, accounts in per.items():
        a = {k: float(np.mean([x[k] for x in accounts])) for k in accounts[0]}
        lines.append(
            f"| {group} | {a['data_days']:,.0f} | {a['data_days_billed_usd']:,.0f} | "
            f"{a['data_days_billed_usd_per_year']:,.0f} | {a['data_days_real_usd']:,.0f} | "
            f"{a['data_days_real_usd_per_year']:,.0f} |"
        )
    return lines


def restores_markdown(trials: list[Trial]) -> list[str]:
    """The trials Tune restored from a checkpoint (a lost node, a failed upload, a resume), as
    each reported it (summary.json's `restore`, from the trial's last result); nothing when every
    trial ran through in one go (so a fault-free sweep's report is as it was)."""
    from rllib_office.orchestration.training.faults import RESTORE, restore_line

    restored = [t for t in trials if t.summary.get(RESTORE)]
    if not restored:
        return []
    lines = ["", f"Restores: {len(restored)} of {len(trials)} trials were restored from a checkpoint "
             "(a lost node, a failed upload or a resume), each as its last result says:", ""]  # fmt: skip
    for t in restored:
        lines.append(f"- {restore_line(t.summary.get('trial', t.group), t.summary[RESTORE])}")
    return lines


def _baseline_notes(baselines: dict) -> list[str]:
    """What the harder offices' baseline rows mean: expected and realized, catalogue means."""
    notes = []
    realized = {n: b for n, b in baselines.items() if b.realized_usd_per_day is not None}
    if realized:
        days = baselines["oracle"].search["settings"]["realized_days"]
        said = ", ".join(
            f"{n.upper()} {b.realized_usd_per_day:,.2f} ± {b.realized_se_usd_per_day:.2f}" for n, b in realized.items()
        )
        notes.append(
            f"Noisy workers: the baseline rows are expected costs (exact); realized over {days:,} seeded days, "
            f"$/day: {said}. The controllers' figures are what their real (noisy) days cost."
        )
    if "best_fixed" in baselines:
        n = len(baselines["oracle"].search["per_profile"])
        notes.append(
            f"Real-time prices: TOU, FLAT and ORACLE are means over the {n} price profiles (the oracle per "
            "profile); BEST_FIXED is the best single points vector over the catalogue."
        )
    return [""] + notes if notes else []


def _offices(exp_dir: Path, trials: list[Trial]) -> dict[str, Any]:
    """Each office the sweep's trials ran (by scenario name, in trial order), from experiment.json."""
    from rllib_office.sim.scenario import load_scenario

    found = {}
    for f in [exp_dir / "experiment.json"] if is_run_folder(exp_dir) else sorted(exp_dir.glob("*/experiment.json")):
        exp = json.loads(f.read_text())
        scenario = load_scenario(exp["scenario"], **exp["scenario_overrides"])
        found.setdefault(scenario.name, scenario)
    names = list(dict.fromkeys(t.summary["scenario"] for t in trials))
    return {n: found[n] for n in names}


def build_report(exp_dir: Path) -> Path:
    """Write the PNGs, results.md and results.json under `exp_dir/report/`; returns that folder."""
    exp_dir = exp_dir.resolve()
    trials, sweep = load_trials(exp_dir)
    offices = _offices(exp_dir, trials)
    if len(offices) > 1:
        return _build_office_reports(exp_dir, trials, sweep, offices)
    (scenario,) = offices.values()
    out = exp_dir / REPORT_DIR
    out.mkdir(exist_ok=True)
    md, numbers = _office_report(out, trials, sweep, scenario)
    (out / "results.md").write_text(md)
    (out / "results.json").write_text(json.dumps(numbers, indent=2))
    return out


def _office_report(out: Path, trials: list[Trial], sweep: Sweep, scenario: Any, office: str = "") -> tuple[str, dict]:
    """One office's results.md text and results.json object, and its PNGs (named for `office`
    when the sweep ran several)."""
    from rllib_office.orchestration.report.plot import plot_groups
    from rllib_office.sim.baselines import all_baselines

    base = all_baselines(scenario)
    figures = group_figures(trials, scenario)
    window = int(trials[0].summary["window_days"])
    lines = group_lines(trials, scenario, base)
    _, paper, _ = paper_figures(sweep.paper)
    per_seed = seed_data_costs(trials)
    claims = {t.group: paper.get(t.kind) for t in trials}
    days = {t.group: len(t.days) for t in trials}
    md = (
        results_markdown(trials, sweep, figures, base)
        + "\n"
        + shows_markdown(lines, figures, base, window, sweep.expect)
        + "\n"
        + paper_against_run_markdown(per_seed, claims, days)
    )
    dips = seed_dips(trials)
    if dips:  # fine-tunings scored with a dip horizon (score.dip_days)
        md += "\n" + dip_markdown(dips, scenario, base)
    numbers = {
        "sweep": sweep.name,
        "scenario": scenario.name,
        "source": trials[0].summary["source"],
        "window_days": window,
        "baselines": {name: b.as_dict() for name, b in base.items()},
        "expect": " ".join(sweep.expect.split()),
        "groups": {g: {k: vars(v) for k, v in stats.items()} for g, stats in figures.items()},
        "shows": lines,
        "data_cost_per_seed": {g: [{"seed": s, "days": dc} for s, dc in v] for g, v in per_seed.items()},
    }
    if dips:
        numbers["dip_per_seed"] = dips
    name, suffix = (f"{sweep.name}, {office}", f"_{office}") if office else (sweep.name, "")
    titles = {"deployed": "deployed cost against real days", "policy": "deterministic policy against real days"}
    for curve, png in (("deployed", "cost_vs_real_days"), ("policy", "policy_vs_real_days")):
        plot_groups(trials, scenario, base, out / f"{png}{suffix}.png", curve, f"{name}: {titles[curve]}")
    first = f"{name}: deployed cost over the first {FIRST_DAYS:,} real days"
    plot_groups(
        trials, scenario, base, out / f"cost_first_{FIRST_DAYS}_days{suffix}.png", "deployed", first, FIRST_DAYS
    )
    return md, numbers


def _build_office_reports(exp_dir: Path, trials: list[Trial], sweep: Sweep, offices: dict[str, Any]) -> Path:
    """A sweep over several offices (`grid: scenario: [...]`): a table and figures per office."""
    out = exp_dir / REPORT_DIR
    out.mkdir(exist_ok=True)
    sections, numbers = [f"# {sweep.name}: results", ""], {}
    for name, scenario in offices.items():
        here = [t for t in trials if t.summary["scenario"] == name]
        md, numbers[name] = _office_report(out, here, sweep, scenario, office=name)
        sections += [f"## {name}", "", *md.splitlines()[2:], ""]  # its own heading instead of the sweep's title
    (out / "results.md").write_text("\n".join(sections))
    (out / "results.json").write_text(json.dumps(numbers, indent=2))
    return out
