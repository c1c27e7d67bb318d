"""Composite Bayesian optimization: a GP on each hour's demand, and each day the points that
maximize a Monte-Carlo acquisition of the day's bill of that demand, screened against TOU's
points of the day.

A day policy of the controller seam (rllib_office.control.controller.DayPolicy), run by the
suite's day loop. The bill is a known function of demand (`Office.outcome`: the tariff times
the demand), and the workers' demand does not depend on the tariff, so the policy models the
demand, not the bill: one BoTorch `SingleTaskGP` with 10 outputs (a batch of independent GPs,
one per hour, each with its own ARD kernel and inferred observation noise: the noise model on
a noisy office) over the day's points scaled to [0, 1]^10, fit on every day it deployed and
nothing else. It never calls the simulator's response (`Office.mean_demand`), the oracle or a
baseline search.

Each day, with g the day's tariff (the observation's price part, `Scenario.day_tariffs`' row):
- before the first GP (`first_fit_days` days in): TOU's action of g plus a seeded
  N(0, sigma^2) per hour, clipped (role `explore`);
- after: the composite objective bill_g(d) = sum_h c_h(g) d_h, with c(g) read from
  `Office.outcome` (the bill of one Wh in each hour: the one place money is computed), as a
  `GenericMCObjective` of the GP's sampled hourly demand (negated: BoTorch maximizes); the
  acquisition (`acquisition`: qUCB, qLogNEI over the days deployed, or qSimpleRegret) is
  maximized by `optimize_acqf` in the box, narrowed to `trust_radius` around the best day seen
  by the GP's mean bill under g. Then `planning.screen.ScreenRule`'s pessimistic bound against
  TOU's points of g, over `members` joint posterior draws of both bills: the plan is deployed
  if it passes (role `plan`), else the posterior-mean plan if it passes (`mean_plan`), else
  TOU's points (`tou`): a plan that fails is never deployed.
`best_action` (the evaluation's): the posterior-mean plan, screened the same way, on seeds of
its own (evaluating does not change the days deployed).

Hyperparameters are refit (`fit_gpytorch_mll`) when the days have grown by `refit_growth`
since the last fit; between fits the GP conditions on the newest `max_train_days` days with the
last hyperparameters. Every draw is seeded from the experiment's seed and the day (torch's own
generator forked around each call), and the state pickles as plain arrays and the
hyperparameters, so a restored policy plans exactly the days an uninterrupted one would. No Ray.
"""

from __future__ import annotations

import math
import time
import warnings
from collections.abc import Mapping
from typing import Any

import gpytorch
import numpy as np
import torch
from botorch.acquisition import qSimpleRegret, qUpperConfidenceBound
from botorch.acquisition.logei import qLogNoisyExpectedImprovement
from botorch.acquisition.objective import GenericMCObjective
from botorch.fit import fit_gpytorch_mll
from botorch.models import SingleTaskGP
from botorch.models.transforms.outcome import Standardize
from botorch.optim import optimize_acqf
from botorch.sampling import IIDNormalSampler, SobolQMCNormalSampler
from gpytorch.mlls import ExactMarginalLogLikelihood

from rllib_office.control.controller import Deploy
from rllib_office.control.day_loop import DayLoop, DayLoopSchedule
from rllib_office.planning.bo_options import CompositeBOOptions
from rllib_office.planning.day_results import PLAN_MS, PLAN_MS_MEAN, plan_time_metrics  # noqa: F401 (result keys)
from rllib_office.planning.screen import DEPLOYED_CANDIDATE, DEPLOYED_DETERMINISTIC, DEPLOYED_TOU, ScreenRule
from rllib_office.sim.baselines import tou_action
from rllib_office.sim.office import Office
from rllib_office.sim.scenario import HOURS, OfficeChoice, Scenario, price_part

# Streams of the experiment's seed: the first days' draws, the day's plan, the evaluations', the fits'.
_EXPLORE_STREAM, _PLAN_STREAM, _BEST_STREAM, _FIT_STREAM = 21, 22, 23, 24
_DTYPE = torch.float64

# Result keys (DayLoop adds them to each iteration's result).
GP_FITS, GP_DAYS = "gp_fits", "gp_days"  # beside day_results' PLAN_MS, PLAN_MS_MEAN
PLAN_CPU_MS_MEAN = "plan_cpu_ms_mean"  # the process's CPU time per plan: the one-core figure on a shared machine
SCREENED_OUT, PLANNED = "screened_out_days", "planned_days"


def hourly_prices(office: Office, tariff: np.ndarray) -> np.ndarray:
    """c (10,) with bill = c . d for the mean worker's demand d (Wh): `Office.outcome`'s bill of
    one Wh in each hour under the tariff (the bill is linear in demand), so the objective bills
    exactly as the office does."""
    unit = np.eye(HOURS)
    return office.outcome(np.full_like(unit, np.nan), unit, np.asarray(tariff, np.float64)).cost_usd


def bill_objective(prices: np.ndarray) -> GenericMCObjective:
    """The composite objective: sampled hourly demand (..., q, 10) -> minus its bill (..., q)."""
    c = torch.as_tensor(prices, dtype=_DTYPE)

    def negative_bill(samples: torch.Tensor, X: torch.Tensor | None = None) -> torch.Tensor:
        return -(samples @ c)

    return GenericMCObjective(negative_bill)


class _Seeded:
    """torch's global generator forked, seeded and thread count set for one call (BoTorch's
    initial conditions and fit retries draw from it), restored after."""

    def __init__(self, seed: int, threads: int) -> None:
        self.seed, self.threads = seed, threads

    def __enter__(self) -> None:
        self._fork = torch.random.fork_rng()
        self._fork.__enter__()
        torch.manual_seed(self.seed)
        self._old = torch.get_num_threads()
        torch.set_num_threads(self.threads)
        self._warnings = warnings.catch_warnings()
        self._warnings.__enter__()
        warnings.simplefilter("ignore")  # BoTorch's input-scaling and optimizer notes, once per day

    def __exit__(self, *exc: object) -> None:
        self._warnings.__exit__(*exc)
        torch.set_num_threads(self._old)
        self._fork.__exit__(*exc)


class CompositeBOPolicy:
    """The day policy of the module doc."""

    def __init__(self, options: CompositeBOOptions, scenario: Scenario, seed: int) -> None:
        self.options = options
        self.scenario = scenario
        self.seed = seed
        self.office = Office(scenario)  # bills demand (Office.outcome) and maps actions to points only
        self.screen = ScreenRule(candidates=1, kappa=options.kappa)
        self.rng = np.random.default_rng([seed, _EXPLORE_STREAM])
        self.x = np.empty((0, HOURS))  # the deployed days' points / points_max, in [0, 1]
        self.y = np.empty((0, HOURS))  # their demand (Wh), as the office reported it
        self.hyper: dict[str, torch.Tensor] | None = None  # the last fit's hyperparameters
        self.fit_days = 0  # days the last fit saw
        self.fits = 0
        self.days = 0
        self.screened_out = 0
        self.planned = 0
        self.plan_ms: list[float] = []
        self.plan_cpu_ms: list[float] = []
        self._open: Deploy | None = None

    # -- the model -------------------------------------------------------------------------------
    def _gp(self, hyper: dict[str, torch.Tensor] | None) -> SingleTaskGP:
        n = self.options.max_train_days
        x = torch.as_tensor(self.x[-n:], dtype=_DTYPE)
        y = torch.as_tensor(self.y[-n:], dtype=_DTYPE)
        gp = SingleTaskGP(x, y, outcome_transform=Standardize(m=HOURS))
        if hyper is not None:
            gp.load_state_dict(hyper, strict=False)
        return gp.eval()

    def model(self) -> SingleTaskGP | None:
        """The GP on the days so far (None before the first fit): hyperparameters refit when the
        days have grown by `refit_growth`, else the last ones on the newest days."""
        if len(self.x) < self.options.first_fit_days:
            return None
        cached = getattr(self, "_cached", None)
        if cached is not None and cached[0] == len(self.x):
            return cached[1]
        if self.hyper is None or len(self.x) >= self.fit_days * self.options.refit_growth:
            seed = int(np.random.default_rng([self.seed, _FIT_STREAM, len(self.x)]).integers(2**31))
            with _Seeded(seed, self._threads):
                gp = self._gp(None).train()
                fit_gpytorch_mll(ExactMarginalLogLikelihood(gp.likelihood, gp))
            # Everything but the outcome standardization (each GP standardizes its own days).
            self.hyper = {k: v.detach().clone() for k, v in gp.state_dict().items() if not k.startswith("outcome")}
            self.fit_days = len(self.x)
            self.fits += 1
        with _Seeded(0, self._threads):
            gp = self._gp(self.hyper)
        self._cached = (len(self.x), gp)
        return gp

    @property
    def _threads(self) -> int:
        return self.options.torch_threads

    def _to_x(self, action: np.ndarray) -> np.ndarray:
        return self.office.points_from_action(np.atleast_2d(action)) / self.scenario.points_max

    def _to_action(self, x: np.ndarray) -> np.ndarray:
        return np.clip(2.0 * np.asarray(x, np.float64) - 1.0, -1.0, 1.0)

    def mean_bills(self, actions: np.ndarray, tariff: np.ndarray) -> np.ndarray:
        """The GP's mean bill (N,) of actions (N, 10) under the tariff."""
        gp = self.model()
        with torch.no_grad():
            mean = gp.posterior(torch.as_tensor(self._to_x(actions), dtype=_DTYPE)).mean.numpy()
        return mean @ hourly_prices(self.office, tariff)

    def screen_bills(self, actions: np.ndarray, tariff: np.ndarray) -> np.ndarray:
        """`members` joint posterior draws of the actions' bills (members, N), seeded by the day:
        the screen's members."""
        gp = self.model()
        seed = int(np.random.default_rng([self.seed, _PLAN_STREAM, self.days, 1]).integers(2**31))
        with _Seeded(seed, self._threads), torch.no_grad():
            post = gp.posterior(torch.as_tensor(self._to_x(actions), dtype=_DTYPE))
            draws = IIDNormalSampler(torch.Size([self.options.members]), seed=seed)(post).numpy()
        return draws @ hourly_prices(self.office, tariff)

    def bound(self, action: np.ndarray, tariff: np.ndarray) -> float:
        """The screen's pessimistic bound of the action's saving against TOU's points of this tariff."""
        bills = self.screen_bills(np.stack([action, self.tou_action(tariff)]), tariff)
        return float(self.screen.bounds(bills[:, :1], bills[:, 1])[0])

    def tou_action(self, tariff: np.ndarray) -> np.ndarray:
        return np.asarray(tou_action(self.scenario, tariff), np.float64)

    # -- the plan --------------------------------------------------------------------------------
    def _acquisition(self, gp: SingleTaskGP, rule: str, tariff: np.ndarray, seed: int):
        o = self.options
        objective = bill_objective(hourly_prices(self.office, tariff))
        sampler = SobolQMCNormalSampler(torch.Size([o.mc_samples]), seed=seed)
        if rule == "qucb":
            return qUpperConfidenceBound(gp, beta=o.ucb_beta, sampler=sampler, objective=objective)
        if rule == "qlognei":
            x = gp.train_inputs[0]
            return qLogNoisyExpectedImprovement(gp, X_baseline=x, sampler=sampler, objective=objective)
        return qSimpleRegret(gp, sampler=sampler, objective=objective)

    def _centre(self, tariff: np.ndarray) -> np.ndarray:
        """The trust region's centre: the deployed day with the least GP mean bill under the tariff."""
        actions = self._to_action(self.x[-self.options.max_train_days :])
        return actions[int(np.argmin(self.mean_bills(actions, tariff)))]

    def plan(self, tariff: np.ndarray, rule: str, seed: int) -> np.ndarray:
        """optimize_acqf's maximizer (q = 1) of the acquisition `rule` of the day's negative bill."""
        o = self.options
        gp = self.model()
        lower, upper = np.zeros(HOURS), np.ones(HOURS)
        if o.trust_radius is not None:  # action units: x = (a + 1) / 2 moves half as far
            centre = self._to_x(self._centre(tariff))[0]
            lower, upper = np.maximum(0.0, centre - o.trust_radius / 2), np.minimum(1.0, centre + o.trust_radius / 2)
        bounds = torch.as_tensor(np.stack([lower, upper]), dtype=_DTYPE)
        with _Seeded(seed, self._threads), gpytorch.settings.fast_pred_var():
            acq = self._acquisition(gp, rule, tariff, seed)
            x, _ = optimize_acqf(
                acq, bounds=bounds, q=1, num_restarts=o.num_restarts, raw_samples=o.raw_samples,
                options={"maxiter": o.maxiter, "seed": seed},
            )  # fmt: skip
        return self._to_action(x.detach().numpy()[0])

    # -- the seam --------------------------------------------------------------------------------
    def next_day(self, obs: np.ndarray) -> Deploy:
        if self._open is not None:
            raise RuntimeError("the previous day was not observed")
        tariff = price_part(self.scenario, obs)
        tou = self.tou_action(tariff)
        if len(self.x) < self.options.first_fit_days:
            noise = self.rng.normal(0.0, self.options.first_days_sigma, HOURS)
            return self._deploy(Deploy(np.clip(tou + noise, -1.0, 1.0), "explore"))
        seed = int(np.random.default_rng([self.seed, _PLAN_STREAM, self.days]).integers(2**31))
        t0, c0 = time.perf_counter(), time.process_time()
        rule = self.options.acquisition
        a = self.plan(tariff, rule, seed)
        role, _ = self.screen.choose(np.array([self.bound(a, tariff)]), math.inf)
        if role != DEPLOYED_CANDIDATE and rule != "qsimple_regret":
            # The acquisition's plan failed: the posterior-mean plan if it passes (ScreenRule's
            # deterministic action), else TOU's points.
            mean = self.plan(tariff, "qsimple_regret", seed)
            role, _ = self.screen.choose(np.array([math.inf]), self.bound(mean, tariff))
            a = mean if role == DEPLOYED_DETERMINISTIC else a
        self.plan_ms.append(1000.0 * (time.perf_counter() - t0))
        self.plan_cpu_ms.append(1000.0 * (time.process_time() - c0))
        self.planned += 1
        if role == DEPLOYED_TOU:
            self.screened_out += 1
            return self._deploy(Deploy(tou, "tou"))
        return self._deploy(Deploy(a, "plan" if role == DEPLOYED_CANDIDATE else "mean_plan"))

    def _deploy(self, d: Deploy) -> Deploy:
        self._open = d
        return d

    def observe(self, outcome: Mapping[str, Any]) -> None:
        """The open day's outcome: its points and demand join the GP's days."""
        if self._open is None:
            raise RuntimeError("no day is open")
        self._open = None
        self.days += 1
        points = np.asarray(outcome["points"], np.float64).reshape(1, HOURS)
        self.x = np.concatenate([self.x, points / self.scenario.points_max])
        self.y = np.concatenate([self.y, np.asarray(outcome["demand_wh"], np.float64).reshape(1, HOURS)])

    def best_action(self, obs: np.ndarray) -> np.ndarray:
        """The posterior-mean plan for the day's tariff, screened (TOU's action before the first GP)."""
        tariff = price_part(self.scenario, obs)
        tou = self.tou_action(tariff)
        if len(self.x) < self.options.first_fit_days:
            return tou
        seed = int(np.random.default_rng([self.seed, _BEST_STREAM, self.days]).integers(2**31))
        a = self.plan(tariff, "qsimple_regret", seed)
        return a if self.bound(a, tariff) <= 0 else tou

    def metrics(self) -> dict[str, float]:
        return {
            GP_FITS: float(self.fits),
            GP_DAYS: float(min(len(self.x), self.options.max_train_days)),
            **plan_time_metrics(self.plan_ms),
            PLAN_CPU_MS_MEAN: float(np.mean(self.plan_cpu_ms)) if self.plan_cpu_ms else math.nan,
            SCREENED_OUT: float(self.screened_out),
            PLANNED: float(self.planned),
        }

    # -- state -----------------------------------------------------------------------------------
    def __getstate__(self) -> dict[str, Any]:
        if self._open is not None:
            raise RuntimeError("a day is open: checkpoint between days only")
        state = self.__dict__.copy()
        state.pop("office")
        state.pop("_cached", None)
        return state

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__dict__.update(state)
        self.office = Office(self.scenario)


def composite_bo_controller(options: CompositeBOOptions, office: OfficeChoice, seed: int) -> DayLoop:
    """The suite's day loop running the policy on the office (its tables, evaluations, checkpoints)."""
    o = options
    schedule = DayLoopSchedule(
        days_per_iteration=o.days_per_iteration, eval_every_days=o.eval_every_days, eval_days=o.eval_days
    )
    policy = CompositeBOPolicy(options, office.office, seed)
    return DayLoop(policy, {"scenario": office.scenario, **office.scenario_overrides}, seed, schedule)
