"""Model-predictive control: each real day, the points that minimize the online ensemble's
predicted bill under that day's tariff, screened against TOU's points of the day.

A day policy of the controller seam (rllib_office.control.controller.DayPolicy), run by the
suite's day loop (control.day_loop.DayLoop). It learns from the days it deployed and nothing
else: the office's outcomes it is handed (`observe`) feed an `OnlineEnsemble` of K bootstrapped
planning models; it never calls the simulator's response (`Office.mean_demand`), the oracle or a
baseline search. Billing a predicted demand (`Office.outcome`: kwh_per_wh * sum_h d_h g_h) is
the tariff's formula, not the workers.

Each day, with g the day's tariff (the observation's price part, `Scenario.day_tariffs`' row):
- before the first fit (`first_fit_days` days in): TOU's action of g plus a seeded N(0, sigma^2)
  per hour (`first_days_sigma`), clipped to [-1, 1], so the first fit sees varied days (role
  `explore`);
- after: the exploration rule's objective f(a) over actions a in [-1, 1]^10,
  thompson: member k's predicted bill (k drawn uniformly per day, seeded),
  optimism: mean_k bill_k - optimism_beta sd_k bill_k, mean: mean_k bill_k,
  minimized by cmaes.CMA (bounds [-1, 1], seeded per day, a fixed budget of `cma_generations` x
  `cma_popsize` candidates, its mean the last plan for the same tariff or TOU's action); the
  plan is the best candidate seen (CMA's mean among them). Then `planning.screen.ScreenRule`'s
  pessimistic bound against TOU's points of g over ALL members: the plan is deployed if it
  passes (role `plan`), else TOU's points (role `tou`): a plan that fails is never deployed.
`best_action` (the evaluation's): the plan of the members' mean bill, screened the same way, on
a generator of its own (evaluating does not change the days deployed).

Everything is seeded from the experiment's seed; the state pickles (the loop checkpoints it) with
the ensemble as its plain state, so a restored policy plans exactly the days an uninterrupted one
would. No Ray.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from rllib_office.cma import import_cmaes
from rllib_office.control.controller import Deploy
from rllib_office.control.day_loop import DayLoop, DayLoopSchedule
from rllib_office.planning.day_results import (  # noqa: F401 (result keys, read by tests and reports)
    FITS,
    PLAN_MS,
    PLAN_MS_MEAN,
    PLANNED,
    PROBES,
    SCREENED_OUT,
    TRACKED_ERROR,
    plan_time_metrics,
)
from rllib_office.planning.ensemble import EnsembleConfig, OnlineEnsemble
from rllib_office.planning.mpc_options import PROBE_STEPS, ModelPredictiveOptions
from rllib_office.planning.prediction import day_inputs, member_bills
from rllib_office.planning.screen import DEPLOYED_CANDIDATE, DEPLOYED_DETERMINISTIC, DEPLOYED_TOU, ScreenRule
from rllib_office.sim.baselines import tou_action
from rllib_office.sim.office import Office
from rllib_office.sim.scenario import HOURS, OfficeChoice, Scenario, price_part  # noqa: F401 (tests read it here)

_EXPLORE_STREAM, _BEST_STREAM = 11, 12  # of the experiment's seed: the days' draws, the evaluations'
BOUNDS = np.array([[-1.0, 1.0]] * HOURS)
_INSIDE = 1.0 - 1e-9  # CMA's mean strictly inside the box


class ModelPredictivePolicy:
    """The day policy of the module doc."""

    def __init__(
        self,
        options: ModelPredictiveOptions,
        ensemble: EnsembleConfig,
        scenario: Scenario,
        seed: int,
        prior: np.ndarray | Callable[[], np.ndarray] | None = None,
    ) -> None:
        """`prior`: the prior's action of each catalogue row (profiles, 10), computed offline from a
        pretrained bundle (rl.prior.prior_actions), or a function that computes it, called the first
        day it is needed (the table is then kept in the state: a restored policy never calls it);
        None: TOU's action is the prior."""
        self.options = options
        self.scenario = scenario
        self._prior_source = prior if callable(prior) else None
        self._prior_table: np.ndarray | None = None
        if prior is not None and not callable(prior):
            self._set_prior(prior)
        self.seed = seed
        self.online = OnlineEnsemble(ensemble)
        self.office = Office(scenario)  # bills predicted demand only (Office.outcome), never the workers
        self.screen = ScreenRule(candidates=1, kappa=options.kappa)
        self.rng = np.random.default_rng([seed, _EXPLORE_STREAM])
        self.last_action: dict[bytes, np.ndarray] = {}  # tariff -> the last action deployed on a day of it
        self.deployed: list[np.ndarray] = []  # every action deployed (best_seen starts from one of them)
        self.best_billed: dict[bytes, tuple[float, np.ndarray]] = {}  # tariff -> least bill, its action
        self.stale: dict[bytes, int] = {}  # tariff -> its days since its bill last beat the anchor's
        self.billed: list[tuple[bytes, float]] = []  # each deployed day's tariff and bill (the probes' budget)
        self.last_probe_day: int | None = None
        self.probes_since_gain = 0  # probes since a bill last beat its tariff's anchor (the interval's backoff)
        self.probes = 0
        self._open_tariff: np.ndarray | None = None
        self.days = 0
        self.screened_out = 0
        self.planned = 0
        self.plan_ms: list[float] = []
        self._open: Deploy | None = None

    def _set_prior(self, table: np.ndarray) -> None:
        table = np.asarray(table, np.float64)
        if table.shape != self.scenario.tariff_catalogue.shape:
            raise ValueError(f"prior: one action per tariff {self.scenario.tariff_catalogue.shape} (got {table.shape})")
        self._prior_table, self._prior_source = table, None

    @property
    def has_prior(self) -> bool:
        return self._prior_table is not None or self._prior_source is not None

    @property
    def prior(self) -> np.ndarray | None:
        """The prior's table (computed now if it was given as a function), None without a prior."""
        if self._prior_source is not None:
            self._set_prior(self._prior_source())
        return self._prior_table

    # -- the pieces ----------------------------------------------------------------------------
    def tou_action(self, tariff: np.ndarray) -> np.ndarray:
        return np.asarray(tou_action(self.scenario, tariff), np.float64)

    def prior_action(self, tariff: np.ndarray) -> np.ndarray:
        """The prior's action of the day's tariff (its catalogue row's), TOU's without a prior or
        for a tariff the catalogue does not hold."""
        if not self.has_prior:
            return self.tou_action(tariff)
        same = np.flatnonzero((self.scenario.tariff_catalogue == tariff).all(axis=1))
        return self.prior[same[0]].copy() if len(same) else self.tou_action(tariff)

    def anchor(self, tariff: np.ndarray) -> np.ndarray:
        """The deployed day of this tariff with the least bill (what the office billed, not a
        prediction), else the prior's action: a known-good plan to start from and fall back on."""
        best = self.best_billed.get(tariff.tobytes())
        return best[1].copy() if best is not None else self.prior_action(tariff)

    def predict_all(self, points: np.ndarray) -> np.ndarray:
        """Each member's demand (K, N, 10) in Wh: PlanningModel.forward for all members at once, in
        float64 numpy (`prediction.StackedMembers`; no torch on a day that refits nothing)."""
        return self.online.stacked().predict_all(points)

    def member_bills(self, actions: np.ndarray, tariff: np.ndarray) -> np.ndarray:
        """Each member's predicted bill (K, N) of actions (N, 10) under the day's tariff."""
        return member_bills(self.office, self.online.stacked(), actions, tariff)

    def bounds(self, actions: np.ndarray, tariff: np.ndarray, bills: np.ndarray | None = None) -> np.ndarray:
        """The screen's pessimistic bound (N,) of each action's (N, 10) saving against TOU's points
        of this tariff (with `screen_anchor`, the larger of that and the bound against the anchor's
        points: a plan must pass both); `bills`: the members' bills of the actions (K, N) where
        the caller has them. The references are billed once for all N."""
        refs = [self.tou_action(tariff)] + ([self.anchor(tariff)] if self.options.screen_anchor else [])
        ref_bills = self.member_bills(np.stack(refs), tariff)
        bills = self.member_bills(actions, tariff) if bills is None else bills
        return np.max([self.screen.bounds(bills, ref_bills[:, j]) for j in range(len(refs))], axis=0)

    def bound(self, action: np.ndarray, tariff: np.ndarray) -> float:
        """`bounds` of one action."""
        return float(self.bounds(action[None, :], tariff)[0])

    def tou_bound(self, action: np.ndarray, tariff: np.ndarray) -> float:
        """The screen's bound against TOU's points alone (the fallback's test)."""
        bills = self.member_bills(np.stack([action, self.tou_action(tariff)]), tariff)
        return float(self.screen.bounds(bills[:, :1], bills[:, 1])[0])

    def _objective(self, rule: str, member: int | None, tariff: np.ndarray):
        beta = self.options.optimism_beta

        def f(actions: np.ndarray) -> np.ndarray:
            bills = self.member_bills(actions, tariff)
            if rule == "thompson":
                return bills[member]
            if rule == "optimism":
                return bills.mean(axis=0) - beta * bills.std(axis=0)
            return bills.mean(axis=0)

        return f

    def plan(
        self,
        tariff: np.ndarray,
        rule: str,
        member: int | None,
        seed: int,
        start: np.ndarray,
        whole_box: bool = False,
        sigma0: float | None = None,
    ) -> np.ndarray:
        """cmaes.CMA's best of `cma_generations` x `cma_popsize` candidates (and its mean) for the
        objective (member k's bill, or the exploration rule's over all members); within the trust
        radius of `start` unless `whole_box` (a probe's; `sigma0`: its initial step, else cma_sigma0)."""
        o = self.options
        f = self._objective(rule, member, tariff)
        x0 = np.clip(start, -_INSIDE, _INSIDE)
        bounds = BOUNDS
        radius = None if whole_box else self.radius(tariff)
        if radius is not None:  # the plan stays within the trust radius of its start, hour by hour
            bounds = np.stack([np.maximum(-1.0, x0 - radius), np.minimum(1.0, x0 + radius)], axis=1)
        sigma = sigma0 or o.cma_sigma0
        sigma = sigma if radius is None else min(sigma, radius)
        # A candidate outside the box is clipped to it (n_max_resampling=0: no rejection sampling).
        cma = import_cmaes().CMA(
            mean=x0, sigma=sigma, bounds=bounds, seed=seed, population_size=o.cma_popsize, n_max_resampling=0
        )
        best_x, best_f = x0, float(f(x0[None, :])[0])
        for _ in range(o.cma_generations):
            xs = np.stack([cma.ask() for _ in range(cma.population_size)])
            fs = f(xs)
            cma.tell(list(zip(xs, fs.tolist(), strict=True)))
            i = int(np.argmin(fs))
            if fs[i] < best_f:
                best_x, best_f = xs[i].copy(), float(fs[i])
        return best_x

    def radius(self, tariff: np.ndarray) -> float | None:
        """The trust radius of a plan for this tariff: `trust_radius` times `trust_growth` for
        every `trust_patience_days` days of the tariff since a bill last beat the anchor's, at
        most 2 (the whole box); None: the whole box."""
        o = self.options
        if o.trust_radius is None:
            return None
        grown = o.trust_radius * o.trust_growth ** (self.stale.get(tariff.tobytes(), 0) // o.trust_patience_days)
        return min(2.0, grown)

    def _start(self, tariff: np.ndarray) -> np.ndarray:
        """CMA-ES's mean (`plan_from`): TOU's action; the last action deployed on a day of this
        tariff (TOU's on the first); or the best of the policy's own deployed days, by the members'
        mean bill under this tariff."""
        rule = self.options.plan_from
        if rule == "yesterday":
            last = self.last_action.get(tariff.tobytes())
            if last is not None:
                return last
        if rule == "best_billed":
            return self.anchor(tariff)
        if rule == "best_seen" and len(self.deployed):
            actions = np.asarray(self.deployed)
            return actions[int(np.argmin(self.member_bills(actions, tariff).mean(axis=0)))]
        return self.tou_action(tariff)

    # -- the seam --------------------------------------------------------------------------------
    def next_day(self, obs: np.ndarray) -> Deploy:
        if self._open is not None:
            raise RuntimeError("the previous day was not observed")
        tariff = price_part(self.scenario, obs)
        tou = self.tou_action(tariff)
        if not self.online.fitted:
            noise = self.rng.normal(0.0, self.options.first_days_sigma, HOURS)
            if not self.has_prior:
                return self._deploy(tariff, Deploy(np.clip(tou + noise, -1.0, 1.0), "explore"))
            if tariff.tobytes() not in self.best_billed:  # a tariff's first day: the prior's action as it is
                return self._deploy(tariff, Deploy(self.prior_action(tariff), "prior"))
            return self._deploy(tariff, Deploy(np.clip(self.anchor(tariff) + noise, -1.0, 1.0), "explore"))
        t0 = time.perf_counter()  # the day's plan: a probe's, and the plan's where no probe is deployed
        probe = self.probe(tariff)
        if probe is not None:
            self.plan_ms.append(1000.0 * (time.perf_counter() - t0))
            return self._deploy(tariff, probe)
        member = int(self.rng.integers(self.options.members)) if self.options.exploration == "thompson" else None
        seed = int(self.rng.integers(2**31))
        start = self._start(tariff)
        a = self.plan(tariff, self.options.exploration, member, seed, start)
        role, _ = self.screen.choose(np.array([self.bound(a, tariff)]), math.inf)
        if role != DEPLOYED_CANDIDATE and self.options.exploration != "mean":
            # The exploring plan failed: the members' mean plan, if it passes (ScreenRule.choose's
            # deterministic action), else TOU's points.
            mean = self.plan(tariff, "mean", None, seed, start)
            role, _ = self.screen.choose(np.array([math.inf]), self.bound(mean, tariff))
            a = mean if role == DEPLOYED_DETERMINISTIC else a
        self.plan_ms.append(1000.0 * (time.perf_counter() - t0))
        self.planned += 1
        if role == DEPLOYED_TOU:
            self.screened_out += 1
            fallback, why = self.fallback(tariff)
            return self._deploy(tariff, Deploy(fallback, why, member))
        return self._deploy(tariff, Deploy(a, "plan" if role == DEPLOYED_CANDIDATE else "mean_plan", member))

    def probe_affordable(self, tariff: np.ndarray) -> bool:
        """The probes' budget (`probe`): the trailing window's mean bill, with today billed at the
        worst day the office has billed so far, stays `margin_usd` below the members' lowest
        estimate of TOU's bill of the window's days (TOU's points are never deployed here, so their
        bill is the members'; their lowest is the pessimistic side for a budget)."""
        o = self.options.probe
        past = self.billed[len(self.billed) - (o.window_days - 1) :] if o.window_days > 1 else []
        keys = [key for key, _ in past] + [tariff.tobytes()]
        tou = {}
        for key in dict.fromkeys(keys):
            g = np.frombuffer(key, np.float64)
            tou[key] = float(self.member_bills(self.tou_action(g)[None, :], g).min())
        worst = max(cost for _, cost in self.billed)
        mean_bill = (sum(cost for _, cost in past) + worst) / len(keys)
        return mean_bill <= float(np.mean([tou[key] for key in keys])) - o.margin_usd

    def probe(self, tariff: np.ndarray) -> Deploy | None:
        """A probe day's deploy (role `probe`), or None: at most one in `every_days` days (times
        `backoff` for each probe since a bill last beat the anchor's), when the budget affords it.
        The plan's steps (`mpc_options.PROBE_STEPS`) are tried in order, the first plan made is
        deployed: `thompson`, the plan over the whole box of one Thompson-drawn member's bill (from
        the anchor or a random start) where that member bills it `gain_usd` below the anchor's
        billed cost; `unseen_swap`, the anchor with two hours swapped into an order no day showed;
        `least_seen_hour`, the anchor with one hour redrawn (only while `redraw_due`). Each makes a
        plan only where it passes the screen against TOU's points (a plan that fails the screen is
        never deployed)."""
        o = self.options.probe
        best = self.best_billed.get(tariff.tobytes())
        if o is None or best is None:
            return None
        interval = o.every_days * o.backoff**self.probes_since_gain
        if self.last_probe_day is not None and self.days - self.last_probe_day < interval:
            return None
        if not self.probe_affordable(tariff):
            return None
        member, seed = int(self.rng.integers(self.options.members)), int(self.rng.integers(2**31))
        steps = {
            "thompson": lambda: self._thompson_probe(tariff, member, seed, best[0]),
            "unseen_swap": lambda: self.unseen_swap(tariff),
            "least_seen_hour": lambda: self._redraw_probe(tariff, seed),
        }
        a = next((a for a in (steps[step]() for step in PROBE_STEPS[o.plan]) if a is not None), None)
        if a is None:
            return None
        self.last_probe_day, self.probes, self.probes_since_gain = (
            self.days,
            self.probes + 1,
            self.probes_since_gain + 1,
        )
        return Deploy(a, "probe", member)

    def _redraw_probe(self, tariff: np.ndarray, seed: int) -> np.ndarray | None:
        """The anchor with the hour whose demand varied least over the days so far set to a seeded
        draw (what no member can propose: a constant hour is a constant output), made only while
        `redraw_due`; None where it is not due or fails the screen."""
        if not self.redraw_due():
            return None
        a = self.anchor(tariff)
        a[self.least_seen_hour()] = np.random.default_rng(seed).uniform(-1.0, 1.0)
        return a if self.bound(a, tariff) <= 0 else None

    def _thompson_probe(self, tariff: np.ndarray, member: int, seed: int, best_cost: float) -> np.ndarray | None:
        """The drawn member's whole-box plan (from the anchor or a random start), or None where that
        member bills it less than `gain_usd` below the anchor's billed cost or it fails the screen."""
        o = self.options.probe
        start = self.anchor(tariff)
        if o.start == "random":
            start = np.random.default_rng(seed).uniform(-1.0, 1.0, HOURS)
        a = self.plan(tariff, "thompson", member, seed, start, True, o.sigma0)
        bills = self.member_bills(a[None, :], tariff)  # billed once: the gate's and the screen's
        if bills[member, 0] > best_cost - o.gain_usd or self.bounds(a[None, :], tariff, bills)[0] > 0:
            return None
        return a

    @staticmethod
    def ranks(points: np.ndarray) -> np.ndarray:
        """Each day's ranks (N, 10) of points (N, 10): 0 for the hour of the lowest points, ties to
        the earlier hour (`prediction.day_inputs`, the rank members' inputs)."""
        return np.rint(day_inputs(np.atleast_2d(points), "ranks") * (HOURS - 1)).astype(np.int64)

    def unseen_swap(self, tariff: np.ndarray) -> np.ndarray | None:
        """The anchor with two hours' actions swapped into an order of the points no real day has
        shown (a rank vector outside the log), the swap the members bill least at their most
        optimistic (the lowest member's bill) first, the first that passes the screen; None where
        every swap's order has been deployed or none passes. An order no day showed is an input no
        rank member was fit on, where its prediction is a guess: the probe bills it. A swap is the
        least change of the anchor's order, and an anchor has 45: its swaps end, until a cheaper
        bill moves the anchor."""
        a = self.anchor(tariff)
        seen = {r.tobytes() for r in self.ranks(self.online.points)}
        i, j = np.triu_indices(HOURS, 1)
        swaps = np.repeat(a[None, :], len(i), axis=0)
        k = np.arange(len(i))
        swaps[k, i], swaps[k, j] = a[j], a[i]
        orders = self.ranks(self.office.points_from_action(swaps))
        fresh = list({r.tobytes(): n for n, r in enumerate(orders) if r.tobytes() not in seen}.values())
        if not fresh:
            return None
        candidates = swaps[fresh]
        bills = self.member_bills(candidates, tariff)
        passing = self.bounds(candidates, tariff, bills) <= 0
        for n in np.argsort(bills.min(axis=0), kind="stable"):
            if passing[n]:
                return candidates[n]
        return None

    def least_seen_hour(self) -> int:
        """The hour whose demand spanned the smallest range over the ensemble's days (the earlier
        hour on ties)."""
        d = self.online.demand
        return int(np.argmin(d.max(axis=0) - d.min(axis=0)))

    def redraw_due(self) -> bool:
        """Whether the least-seen hour may be redrawn: on any due day, or (`redraw_after_days`)
        only once that many days have passed since the last probe."""
        after = self.options.probe.redraw_after_days
        return after is None or self.last_probe_day is None or self.days - self.last_probe_day >= after

    def fallback(self, tariff: np.ndarray) -> tuple[np.ndarray, str]:
        """What a day deploys when no plan passes, and its role: with a prior, the anchor if the
        screen says it beats TOU's points (`tou_bound` <= 0); else TOU's action."""
        if self.has_prior:
            anchor = self.anchor(tariff)
            if self.tou_bound(anchor, tariff) <= 0:
                return anchor, "anchor"
        return self.tou_action(tariff), "tou"

    def _deploy(self, tariff: np.ndarray, d: Deploy) -> Deploy:
        self._open_tariff = tariff
        self.last_action[tariff.tobytes()] = d.action
        self.deployed.append(d.action)
        self._open = d
        return d

    def observe(self, outcome: Mapping[str, Any]) -> None:
        """The open day's outcome: its points and demand (and tariff profile) join the ensemble's days."""
        if self._open is None:
            raise RuntimeError("no day is open")
        self._open, action = None, self._open.action
        key = self._open_tariff.tobytes()
        cost = float(outcome["cost_usd"])
        self.billed.append((key, cost))
        if key not in self.best_billed or cost < self.best_billed[key][0]:
            self.probes_since_gain = 0 if key in self.best_billed else self.probes_since_gain
            self.best_billed[key] = (cost, np.asarray(action, np.float64).copy())
            self.stale[key] = 0
        else:
            self.stale[key] = self.stale.get(key, 0) + 1
        self.days += 1
        self.online.add_outcome(outcome, refit=self.surprised(action, cost))

    def surprised(self, action: np.ndarray, cost: float) -> bool:
        """Whether the open day billed more than `refit_on_surprise_usd` above the members' mean
        prediction of its bill (its members, before this day joins them)."""
        threshold = self.options.refit_on_surprise_usd
        if threshold is None or not self.online.fitted:
            return False
        predicted = float(self.member_bills(np.asarray(action, np.float64)[None, :], self._open_tariff).mean())
        return cost - predicted > threshold

    def best_action(self, obs: np.ndarray) -> np.ndarray:
        """The members' mean plan for the day's tariff, screened (TOU's action before the first fit)."""
        tariff = price_part(self.scenario, obs)
        tou = self.tou_action(tariff)
        if not self.online.fitted:
            return self.anchor(tariff) if self.has_prior else tou
        seed = int(np.random.default_rng([self.seed, _BEST_STREAM, self.days]).integers(2**31))
        a = self.plan(tariff, "mean", None, seed, self._start(tariff))
        return a if self.bound(a, tariff) <= 0 else self.fallback(tariff)[0]

    def metrics(self) -> dict[str, float]:
        return {
            **self.online.metrics(),
            **plan_time_metrics(self.plan_ms),
            SCREENED_OUT: float(self.screened_out),
            PLANNED: float(self.planned),
            PROBES: float(self.probes),
        }

    # -- state -----------------------------------------------------------------------------------
    def __getstate__(self) -> dict[str, Any]:
        if self._open is not None:
            raise RuntimeError("a day is open: checkpoint between days only")
        state = self.__dict__.copy()
        state["online"] = (self.online.config, self.online.get_state())
        state["_prior_table"], state["_prior_source"] = self.prior, None  # the table, never the function
        state.pop("office")
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        config, ensemble = state.pop("online")
        if "prior" in state:  # a state pickled when the table was a plain attribute
            state["_prior_table"], state["_prior_source"] = state.pop("prior"), None
        self.__dict__.update(state)
        self.online = OnlineEnsemble(config)
        self.online.set_state(ensemble)
        self.office = Office(self.scenario)


def model_predictive_controller(
    options: ModelPredictiveOptions,
    ensemble: EnsembleConfig,
    office: OfficeChoice,
    seed: int,
    prior: np.ndarray | Callable[[], np.ndarray] | None = None,
) -> DayLoop:
    """The suite's day loop running the policy on the office (its tables, evaluations, checkpoints);
    `prior`: the prior's action table (rl.prior.prior_actions of `options.prior`) or a function
    that computes it (`ModelPredictivePolicy`), None for TOU's."""
    o = options
    schedule = DayLoopSchedule(
        days_per_iteration=o.days_per_iteration, eval_every_days=o.eval_every_days, eval_days=o.eval_days
    )
    policy = ModelPredictivePolicy(options, ensemble, office.office, seed, prior)
    return DayLoop(policy, {"scenario": office.scenario, **office.scenario_overrides}, seed, schedule)
