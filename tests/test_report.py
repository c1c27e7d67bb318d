"""The report's figures on hand-made day tables whose answers are known, and the paper's words
(tune_configs/paper_reported.yaml) as the report and the docs quote them."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from rllib_office.orchestration.report.tables import Stat, Trial, group_figures, mean_curve
from rllib_office.sim.baselines import all_baselines
from rllib_office.sim.scenario import load_scenario

SCENARIO = load_scenario("officelearn-2021")
BASE = all_baselines(SCENARIO)
TOU, ORACLE = BASE["tou"].usd_per_day, BASE["oracle"].usd_per_day


def _trial(cost: np.ndarray, group: str = "g", planning_days: int = 0, window: int = 10) -> Trial:
    n = len(cost)
    days = pd.DataFrame(
        {"day": np.arange(n), "cost_usd": cost, "co2_kg": np.full(n, 2.0), "energy_kwh": np.full(n, 400.0)}
    )
    evals = pd.DataFrame({"day": np.arange(0, n + 1, 10), "cost_usd": np.full(len(range(0, n + 1, 10)), 50.0)})
    summary = {
        "window_days": window,
        "tou_usd_per_day": TOU,
        "oracle_usd_per_day": ORACLE,
        "oracle_usd_per_year": BASE["oracle"].usd_per_year,
        "simulated_days": 7,
        "wall_time_s": 3.0,
        "planning_days": planning_days,
    }
    return Trial(group=group, kind="online_sac", summary=summary, days=days, evals=evals)


def _annual(usd_per_day: float) -> float:
    return SCENARIO.business_days_per_year * usd_per_day + SCENARIO.social_game_usd_per_year


def test_cost_at_days_converged_and_data_cost_of_one_run():
    cost = np.r_[np.full(1500, TOU + 10.0), np.full(500, ORACLE)]  # above TOU, then at the oracle
    f = group_figures([_trial(cost)], SCENARIO)["g"]
    assert f["usd_per_year_at_1000"].mean == pytest.approx(_annual(TOU + 10.0))
    assert f["usd_per_year_at_4000"].mean is None and f["usd_per_year_at_4000"].text() == ""  # shorter run: blank
    assert f["converged_usd_per_year"].mean == pytest.approx(_annual(ORACLE))
    assert f["regret_usd_per_year"].mean == pytest.approx(0.0, abs=1e-6)
    assert f["cumulative_regret_usd"].mean == pytest.approx(1500 * (TOU + 10.0 - ORACLE))
    assert f["usd_per_year_at_100"].mean == pytest.approx(_annual(TOU + 10.0))
    assert f["cumulative_regret_usd_at_250"].mean == pytest.approx(250 * (TOU + 10.0 - ORACLE))
    assert f["cumulative_regret_usd_at_1000"].mean == pytest.approx(1000 * (TOU + 10.0 - ORACLE))
    # The 10-day trailing mean drops below TOU on the 1502nd day (index 1501 holds 8 high days of 10).
    trailing = pd.Series(cost).rolling(10, min_periods=1).mean().to_numpy()
    assert f["data_cost_days"].mean == int(np.flatnonzero(trailing >= TOU)[-1]) + 1
    assert f["co2_kg_per_year"].mean == pytest.approx(2.0 * SCENARIO.business_days_per_year)


def test_a_dagger_table_starts_with_its_tou_days_which_count_as_data_cost():
    cost = np.r_[np.full(1000, TOU), np.full(300, ORACLE)]  # the planning model's data days, billed as TOU
    f = group_figures([_trial(cost, "dagger", planning_days=5000)], SCENARIO)["dagger"]
    assert f["real_days"].mean == 1300 and f["planning_days"].mean == 5000  # planning days are never real days
    assert f["data_cost_days"].mean == 1000  # TOU is not below TOU: those days count
    assert f["usd_per_year_at_1000"].mean == pytest.approx(_annual(TOU))
    assert f["cumulative_regret_usd"].mean == pytest.approx(1000 * (TOU - ORACLE))
    assert f["cumulative_regret_usd_at_250"].mean == pytest.approx(250 * (TOU - ORACLE))
    assert f["cumulative_regret_usd_at_1000"].mean == pytest.approx(1000 * (TOU - ORACLE))


def test_mean_and_standard_error_over_seeds():
    trials = [_trial(np.full(100, v), "g") for v in (40.0, 50.0, 60.0)]
    f = group_figures(trials, SCENARIO)["g"]["converged_usd_per_year"]
    sem = np.std([_annual(v) for v in (40.0, 50.0, 60.0)], ddof=1) / math.sqrt(3)
    assert f.mean == pytest.approx(_annual(50.0)) and f.sem == pytest.approx(sem) and f.n == 3
    curve = mean_curve(trials)
    assert curve["mean"].iloc[-1] == pytest.approx(50.0) and curve["sem"].iloc[-1] == pytest.approx(10 / math.sqrt(3))


def test_a_trial_that_never_beats_tou_is_counted_not_hidden():
    s = Stat.of([100.0, None, 300.0])
    assert s.mean == 200.0 and s.n == 2 and s.missing == 1
    assert s.text(",.0f", "never") == "200 ± 100 (1 of 3: never)"
    assert Stat.of([None, None]).text(",.0f", "never") == "never"
    above = _trial(np.full(200, TOU + 5.0))
    assert group_figures([above], SCENARIO)["g"]["data_cost_days"].text(",.0f", "never") == "never"


def test_savings_against_flat_by_hand():
    """officelearn-2021's Flat: $134.24/day, 500 workers x 1,262.74 Wh = 631.37 kWh/day, 37,230 kg
    CO2/yr (0.52 lb/kWh x 250 days); a controller converged at $50/day and 400 kWh/day (2 kg
    CO2/day, 500 kg/yr) saves $84.24/day, 231.4 kWh/day and 36,730 kg CO2/yr; TOU saves $58.36/day,
    as the paper's $45/day (its office) is quoted beside. Above the table, the note that the
    framing is the suite's and that the paper's Flat (about $120/day, read off its plots) is
    $14.24/day below this office's $134.24."""
    from rllib_office.orchestration.report.build import paper_figures, savings_markdown

    cost = np.r_[np.full(50, 90.0), np.full(10, 50.0)]  # the last 10-day window at $50/day
    figures = group_figures([_trial(cost)], SCENARIO)
    _, paper, baselines = paper_figures("main")
    lines = savings_markdown(figures, BASE, {"g": "offline_online_sac"}, paper, baselines)
    row = next(line for line in lines if line.startswith("| g |"))
    assert row == "| g | 50.00 | 84.24 | 400.0 | 231.4 | 36,730 | 78 |"
    tou = next(line for line in lines if line.startswith("| TOU |"))
    assert tou.split(" | ")[2] == "58.36" and tou.endswith("| 45 |")
    assert next(line for line in lines if line.startswith("| FLAT |")).startswith("| FLAT | 134.24 | 0 | 631.4 |")
    note = lines[lines.index("## Savings against Flat (converged: the last window's mean)") + 2]
    assert note.startswith("Saved against Flat is the suite's framing, not the paper's")
    assert "The paper's Flat is about $120/day, read off" in note and "Flat here costs $134.24/day" in note
    assert "each saved $/day here is $14.24 more" in note
    # No paper section, no paper figures: the table alone.
    _, none, no_baselines = paper_figures("harder_offices")
    assert none == {} and no_baselines == {}
    plain = savings_markdown(figures, BASE, {"g": "offline_online_sac"}, none, no_baselines)
    assert plain[3].startswith("| controller |") and plain[-1] == "| FLAT | 134.24 | 0 | 631.4 | 0 | 0 | |"


def paper_sentences_markdown() -> list[str]:
    """Every sentence of tune_configs/paper_reported.yaml, one table row each (a sentence two
    sections share, once), and the figure read off a plot: docs/results.md quotes these rows."""
    from rllib_office.orchestration.report.build import paper_reported

    def flat(text: str) -> str:
        return " ".join(text.split())

    data = paper_reported()
    lines = ["| controller | the paper's words | where | the suite's reading |", "|---|---|---|---|"]
    entries = [(name.upper(), fig) for name, fig in data.baselines.items()]
    for section, kinds in data.sections.items():
        entries += [(f"`{kind}` ({section})", fig) for kind, fig in kinds.items()]
    seen = set()
    for who, fig in entries:
        if fig.read_off:
            said = f"about ${fig.usd_per_day:g}/day (read off a plot, not a sentence)"
            lines.append(f"| {who} | {said} | {flat(fig.read_off)} | {flat(fig.reading)} |")
        for q in fig.quotes:
            if (who.split(" (")[0], q.text) not in seen:
                seen.add((who.split(" (")[0], q.text))
                lines.append(f'| {who} | "{flat(q.text)}" | {q.where} | {flat(q.reading)} |')
        if fig.note:
            lines.append(f"| {who} | | | {flat(fig.note)} |")
    return lines


ROOT = Path(__file__).resolve().parents[1]
# Pages that quote the paper, and the quoted words of their own that are not the paper's.
QUOTING_PAGES = ("README.md", "docs/results.md", "docs/practitioner.md", "docs/simulator.md")
OWN_WORDS = {"never", "saved $/day", "saved against flat", "savings against flat", "commit", "best found"}


def _quoted(page: str) -> list[str]:
    """The double-quoted phrases of a Markdown page, outside code, whitespace made single spaces."""
    text = re.sub(r"```.*?```", " ", (ROOT / page).read_text(), flags=re.S)
    text = " ".join(re.sub(r"`[^`]*`", " ", text).split())
    return re.findall(r'"([^"]+)"', text)


def test_docs_results_quotes_every_sentence_of_paper_reported_yaml():
    """docs/results.md's table of the paper's words is the YAML's, row for row: a sentence, its
    section or the suite's reading changed in tune_configs/paper_reported.yaml fails here until
    the page is re-quoted."""
    page = (ROOT / "docs" / "results.md").read_text()
    missing = [row for row in paper_sentences_markdown() if row not in page]
    assert not missing, f"docs/results.md does not quote these rows of tune_configs/paper_reported.yaml: {missing}"


def test_the_docs_quote_the_paper_only_as_paper_reported_yaml_has_it():
    """Every phrase the README and docs put in quotation marks is the paper's words as the YAML
    has them (a part of one of its sentences; `...` marks a cut), or one of the pages' own words."""
    from rllib_office.orchestration.report.build import paper_reported

    data = paper_reported()
    figures = [*data.baselines.values(), *(f for kinds in data.sections.values() for f in kinds.values())]
    sentences = [" ".join(q.text.split()) for f in figures for q in f.quotes]
    for page in QUOTING_PAGES:
        stray = [
            q
            for q in _quoted(page)
            if q.lower() not in OWN_WORDS
            and not any(all(part.strip() in s for part in q.split("...")) for s in sentences)
        ]
        assert not stray, f"{page} quotes words that tune_configs/paper_reported.yaml does not have: {stray}"


def test_the_paper_against_this_run_counts_the_seeds_that_agree():
    """Per seed, the data cost as the tables derive it, set against the paper's: a claim of 0
    holds only in a seed below TOU from its first window; a round claim within 25%."""
    from rllib_office.orchestration.report.build import paper_figures
    from rllib_office.orchestration.report.text import paper_against_run_markdown, seed_data_costs

    below = np.full(300, TOU - 5.0)
    rise = np.r_[np.full(100, TOU - 5.0), np.full(60, TOU + 20.0), np.full(140, TOU - 5.0)]
    trials = []
    for seed, cost in enumerate((below, rise, np.full(300, TOU + 5.0))):
        t = _trial(cost, group="Offline-Online SAC")
        t.summary["seed"] = seed
        trials.append(t)
    per_seed = seed_data_costs(trials)
    assert [s for s, _ in per_seed["Offline-Online SAC"]] == [0, 1, 2]
    dc = [d for _, d in per_seed["Offline-Online SAC"]]
    assert dc[0] == 0 and dc[1] is not None and dc[1] > 100 and dc[2] is None
    _, paper, _ = paper_figures("main")
    group = "Offline-Online SAC"
    text = paper_against_run_markdown(per_seed, {group: paper["offline_online_sac"]}, {group: 300})
    assert f"seed 0: 0, seed 1: {dc[1]:,}, seed 2: never" in text and "It holds in 1 of 3 seeds" in text
    assert "not within 300 days" in text
    online = {"Online SAC": [(0, 7_000), (1, 5_000), (2, None)]}
    text = paper_against_run_markdown(online, {"Online SAC": paper["online_sac"]}, {"Online SAC": 10_000})
    assert "It holds in 1 of 3 seeds; 1 beat TOU sooner and 1 later or never than the paper's 8,000 days" in text


def test_a_fine_tunings_dip_and_pretrained_policy_per_seed_by_hand():
    """Window 10, horizon 100: seed 0 stays at its first evaluation (dip 0); seed 1 pays 20 above
    it for days 40-69, so its worst window is 20 above, first reached on day 49 (days 40-49, all
    high), TOU + 15 is above TOU, and its data cost is 77 (day 76's window holds 3 high days, 20 x
    3/10 >= 5 above the start; day 77's 2); a trial without a dip horizon is left out."""
    from rllib_office.orchestration.report.text import DIP_DAYS, dip_markdown, seed_dips

    start = TOU - 5.0
    flat, rise = np.full(200, start), np.r_[np.full(40, start), np.full(30, start + 20.0), np.full(130, start)]
    trials = []
    for seed, cost in enumerate((flat, rise)):
        t = _trial(cost, group="Offline-Online X")
        t.evals["cost_usd"] = start - 10.0  # the policy improves; the dip is against where it started
        t.evals.loc[0, "cost_usd"] = start
        t.summary.update({"seed": seed, DIP_DAYS: 100})
        trials.append(t)
    trials.append(_trial(rise, group="Online SAC"))  # no dip horizon: not a fine-tuning
    dips = seed_dips(trials)
    assert list(dips) == ["Offline-Online X"]
    s0, s1 = dips["Offline-Online X"]
    assert (s0["dip_usd_per_day"], s0["data_cost_days"]) == (0.0, 0)
    assert s1["dip_usd_per_day"] == pytest.approx(20.0) and s1["dip_peak_day"] == 49 and s1["data_cost_days"] == 77
    assert s1["worst_window_usd_per_day"] == pytest.approx(TOU + 15.0)
    md = dip_markdown(dips, SCENARIO, BASE)
    days = SCENARIO.business_days_per_year
    row = (
        f"| Offline-Online X | 1 | {_annual(start):,.0f} | {20.0 * days:,.0f} | 49 | {_annual(TOU + 15.0):,.0f} | "
        f"{15.0 * days:,.0f} | 77 |"
    )
    assert row in md and "within the first 100 real days" in md


def test_the_paper_offices_baselines_are_searched_once_a_process_and_handed_out_as_copies(monkeypatch):
    """A report calls all_baselines per office, a test process for every kept sweep: the
    exhaustive oracle (about 5 s of CPU) runs once per content; a caller's edit stays its own."""
    import rllib_office.sim.baselines as baselines

    scenario = load_scenario("officelearn-2021", people_seed=7)  # content no other test asks for
    calls = []
    search = baselines._compute_baselines
    monkeypatch.setattr(baselines, "_compute_baselines", lambda *a: calls.append(a) or search(*a))
    first = all_baselines(scenario)
    first["oracle"].search["edited"] = True
    again = all_baselines(scenario)
    assert len(calls) == 1 and "edited" not in again["oracle"].search
    assert again["oracle"].usd_per_day == first["oracle"].usd_per_day
