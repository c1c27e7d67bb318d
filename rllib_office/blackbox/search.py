"""An Optuna study as a day-by-day controller: ask a candidate, bill it, tell its cost.

Each real day deploys one of three things (`Deploy.role`):
- `candidate`: a new point the sampler asks for; its bill is told to the study (the only tell);
- `recheck`: a candidate billed again before it may become the incumbent
  (`incumbent_min_days` > 1, for a noisy office); nothing is told, the bill joins its record;
- `commit`: the incumbent, deployed on all days but every `explore_every_days`-th (its bill joins
  its record too).
The incumbent is the point with the lowest MEAN bill among those billed at least
`incumbent_min_days` times. On a noisy office one lucky day therefore cannot make a point the
incumbent: it is billed again first, and every commit day re-bills the incumbent, so a mean that
was lucky regresses and a better point takes over. On a deterministic office (officelearn-2021)
`incumbent_min_days: 1` makes the incumbent the best day seen.
The study (storage and sampler, RNG included) is part of the state, so a restored search asks
exactly what the uninterrupted one would have.

`ContextualSearch` (`blackbox.context: observation`) keeps one such search per distinct
observation: on a real-time-price office whose days each show one of a catalogue of price
profiles, a search per profile, each started from TOU of its own tariff and told only its own
days' bills. It can reach the per-profile oracle where one vector for every day cannot, at the
price of every search learning from its share of the days.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Mapping
from typing import Any, Literal, get_args

import numpy as np
import optuna
from optuna.distributions import FloatDistribution

from rllib_office.blackbox.options import BlackBoxKind, BlackBoxRun
from rllib_office.cma import import_cmaes
from rllib_office.control.controller import Deploy
from rllib_office.sim.baselines import tou_action
from rllib_office.sim.scenario import HOURS

import_cmaes()  # before Optuna's CmaEsSampler imports it (lazily, when it first samples): without scipy.stats

# One parameter per hour: the env's action a in [-1, 1] (points = points_max / 2 (a + 1)).
PARAMS = tuple(f"a{h:02d}" for h in range(HOURS))
DISTRIBUTIONS = {name: FloatDistribution(-1.0, 1.0) for name in PARAMS}
Role = Literal["candidate", "recheck", "commit"]  # what a day deploys (the module docstring)
INCUMBENT_COST = "incumbent_cost_usd_per_day"  # the incumbent's mean bill (result key)


def make_sampler(exp: BlackBoxRun, start: dict[str, float] | None) -> optuna.samplers.BaseSampler:
    """The kind's Optuna sampler, seeded with the experiment's seed; an unknown kind is refused
    (never served by random search: a new kind must say which sampler it is)."""
    s = optuna.samplers
    if exp.kind == "cmaes":
        o = exp.cmaes
        with warnings.catch_warnings():  # x0 and sigma0 are deprecated (optuna 4.9), kept until 6.0
            warnings.simplefilter("ignore", FutureWarning)
            # Trial 0 is always sampled apart (no search space is known yet): it is TOU, enqueued.
            return s.CmaEsSampler(
                x0=start,
                sigma0=o.sigma0,
                popsize=o.popsize,
                n_startup_trials=0,
                warn_independent_sampling=False,
                seed=exp.seed,
            )
    if exp.kind == "tpe":
        o = exp.tpe
        return s.TPESampler(
            n_startup_trials=o.n_startup_trials,
            n_ei_candidates=o.n_ei_candidates,
            multivariate=o.multivariate,
            seed=exp.seed,
        )
    if exp.kind == "gp":
        o = exp.gp
        with warnings.catch_warnings():  # deterministic_objective is marked experimental
            warnings.simplefilter("ignore", optuna.exceptions.ExperimentalWarning)
            return s.GPSampler(
                n_startup_trials=o.n_startup_trials, deterministic_objective=o.deterministic_objective, seed=exp.seed
            )
    if exp.kind == "random_search":
        return s.RandomSampler(seed=exp.seed)
    raise ValueError(f"no Optuna sampler for black-box kind {exp.kind!r} (known: {', '.join(get_args(BlackBoxKind))})")


class _BetweenDays:
    """What both searches share as a day policy (rllib_office.control.controller.DayPolicy):
    a day's outcome is its bill, and a search is checkpointed between days only (a day deployed
    and not yet billed has a study trial open, which Optuna cannot carry over)."""

    _open: Any  # the day deployed and not yet billed (None between days)

    def observe(self, outcome: Mapping[str, Any]) -> None:
        """The open day's outcome: a search learns from its bill alone."""
        self.billed(float(outcome["cost_usd"]))  # type: ignore[attr-defined]: each search's own

    def metrics(self) -> dict[str, float]:
        return {INCUMBENT_COST: self.incumbent_cost()}  # type: ignore[attr-defined]

    def __getstate__(self) -> dict[str, Any]:
        if self._open is not None:
            raise RuntimeError("a day is open: checkpoint between days only")
        return self.__dict__.copy()


class DaySearch(_BetweenDays):
    """The optimizer and its incumbent over real days (see the module docstring)."""

    def __init__(self, exp: BlackBoxRun, tariff: np.ndarray | None = None) -> None:
        """`tariff`: the one TOU starts from (default: the office's; with a catalogue of day
        tariffs, their mean: one vector for every day)."""
        optuna.logging.set_verbosity(optuna.logging.WARNING)
        b = exp.blackbox
        self.explore_every = b.explore_every_days
        self.min_days = b.incumbent_min_days
        start = None
        if b.start_from == "tou":
            scenario = exp.office
            a = tou_action(scenario, scenario.tariff_catalogue.mean(axis=0) if tariff is None else tariff)
            start = {name: float(v) for name, v in zip(PARAMS, a, strict=True)}
        self.study = optuna.create_study(direction="minimize", sampler=make_sampler(exp, start))
        if start is not None:  # TOU is the first candidate (and CMA-ES's mean)
            self.study.enqueue_trial(start)
        self.actions: dict[int, np.ndarray] = {}  # trial number -> its action
        self.bills: dict[int, list[float]] = {}  # trial number -> every day it was billed ($)
        self.recheck: list[int] = []  # candidates to bill again before they may be the incumbent
        self.incumbent: int | None = None
        self.days = 0
        self._open: tuple[Deploy, Any] | None = None

    # -- the day's decision ------------------------------------------------------------------
    def next_day(self, obs: np.ndarray | None = None) -> Deploy:
        """What to deploy today (call `billed` with its bill before the next day); one vector
        whatever the day's observation."""
        if self._open is not None:
            raise RuntimeError("the previous day was not billed")
        explore = self.incumbent is None or (self.days + 1) % self.explore_every == 0
        trial = None
        if not explore:
            d = Deploy(self.actions[self.incumbent], "commit", self.incumbent)
        elif self.recheck:
            n = self.recheck[0]
            d = Deploy(self.actions[n], "recheck", n)
        else:
            trial = self.study.ask(DISTRIBUTIONS)
            action = np.array([trial.params[name] for name in PARAMS], np.float64)
            self.actions[trial.number] = action
            d = Deploy(action, "candidate", trial.number)
        self._open = (d, trial)
        return d

    def billed(self, cost_usd: float) -> None:
        """Today's bill: told to the study for a new candidate, added to the point's record."""
        d, trial = self._open
        self._open = None
        self.days += 1
        if d.role == "candidate":
            self.study.tell(trial, cost_usd)
            self.bills[d.trial] = []
        self.bills[d.trial].append(float(cost_usd))
        self._update(d.trial)

    def _mean(self, n: int) -> float:
        return float(np.mean(self.bills[n]))

    def _update(self, n: int) -> None:
        """Keep `n` for a recheck while it may still beat the incumbent; re-pick the incumbent."""
        best = math.inf if self.incumbent is None else self._mean(self.incumbent)
        if n in self.recheck:
            self.recheck.remove(n)
        if len(self.bills[n]) < self.min_days and self._mean(n) < best:
            self.recheck.insert(0, n)  # bill it again on the next exploring day
        eligible = [k for k, v in self.bills.items() if len(v) >= self.min_days]
        if eligible:
            self.incumbent = min(eligible, key=lambda k: (self._mean(k), k))

    # -- what the run reports ----------------------------------------------------------------
    def best_action(self, obs: np.ndarray | None = None) -> np.ndarray | None:
        """The incumbent's action (before there is one: the best mean bill so far), whatever the
        observation."""
        if self.incumbent is not None:
            return self.actions[self.incumbent]
        if not self.bills:
            return None
        return self.actions[min(self.bills, key=lambda k: (self._mean(k), k))]

    def incumbent_cost(self) -> float:
        return math.nan if self.incumbent is None else self._mean(self.incumbent)


class ContextualSearch(_BetweenDays):
    """One `DaySearch` per distinct observation (see the module docstring). The observation must
    tell the day's context exactly (a catalogue's price profile): a continuous one would start a
    search every day (the experiment config refuses it)."""

    def __init__(self, exp: BlackBoxRun) -> None:
        self.exp = exp
        self.searches: dict[bytes, DaySearch] = {}  # observation -> its search, in order of first sight
        self._open: bytes | None = None

    @staticmethod
    def _key(obs: np.ndarray) -> bytes:
        return np.asarray(obs, np.float32).tobytes()

    def _search(self, obs: np.ndarray) -> DaySearch:
        key = self._key(obs)
        if key not in self.searches:
            # Its own sampler seed (k-th context seen), and TOU of the observed tariff to start from.
            seed = int(np.random.SeedSequence([self.exp.seed, len(self.searches)]).generate_state(1)[0] % 2**31)
            run = self.exp.model_copy(update={"seed": seed})
            self.searches[key] = DaySearch(run, tariff=np.asarray(obs, np.float64))
        return self.searches[key]

    def next_day(self, obs: np.ndarray) -> Deploy:
        """Today's deployment by the search of today's observation."""
        d = self._search(obs).next_day()
        self._open = self._key(obs)
        return d

    def billed(self, cost_usd: float) -> None:
        """Today's bill, to the search that chose today's points."""
        key, self._open = self._open, None
        self.searches[key].billed(cost_usd)

    def best_action(self, obs: np.ndarray) -> np.ndarray | None:
        """The incumbent of the observation's search; for an observation not seen yet, its TOU
        (the search's first candidate), so the evaluation deploys what the first such day would."""
        search = self.searches.get(self._key(obs))
        if search is not None and search.best_action() is not None:
            return search.best_action()
        return tou_action(self.exp.office, np.asarray(obs, np.float64))

    def incumbent_cost(self) -> float:
        """The mean over contexts of their incumbents' mean bills (NaN before any)."""
        costs = [s.incumbent_cost() for s in self.searches.values() if s.incumbent is not None]
        return float(np.mean(costs)) if costs else math.nan

    @property
    def days(self) -> int:
        return sum(s.days for s in self.searches.values())


def day_search(exp: BlackBoxRun) -> DaySearch | ContextualSearch:
    """The search `blackbox.context` asks for."""
    return ContextualSearch(exp) if exp.blackbox.context == "observation" else DaySearch(exp)
