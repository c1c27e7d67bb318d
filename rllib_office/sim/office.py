"""The office's day: points in, demand, money, carbon and the controller's reward out.

`Office.evaluate` is the single place where a day's outcome is computed; the env, the
baselines, the oracle and the dataset checks all call it, so a figure can never be computed two
ways. In a noisy office `evaluate(p)` is the expected day (the mean worker's expected demand,
exact: the noise is mean-preserving and the mean is linear) and `evaluate(p, rng=...)` one
realized day; in an office with a tariff catalogue each day's tariff is passed in.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit

from rllib_office.errors import ConfigError
from rllib_office.sim.responses import Workers, make_workers, noisy_mean, response_fn, weighted_mean
from rllib_office.sim.scenario import HOURS, Scenario


@dataclass(frozen=True)
class DayOutcome:
    """Outcomes of N days; each field has leading dimension N."""

    points: np.ndarray  # (N, 10) the signal the workers saw
    demand_wh: np.ndarray  # (N, 10) the mean worker's demand per hour
    energy_kwh: np.ndarray  # (N,) the office's day
    cost_usd: np.ndarray  # (N,) the office's day, against the tariff
    co2_kg: np.ndarray  # (N,)
    penalty: np.ndarray  # (N,) bool: the mean worker's day fell below d_hat
    reward: np.ndarray  # (N,)


# Reward kinds, by their names in the scenario file.
REWARDS = {"log_cost_regularized": 0, "log_cost": 1, "neg_cost": 2}


@njit(cache=True)
def _points(a: np.ndarray, half: float) -> np.ndarray | None:
    """p = half (clip(a, -1, 1) + 1); None when any action is NaN or inf."""
    p = np.empty_like(a)
    for i in range(a.shape[0]):
        for h in range(a.shape[1]):
            x = a[i, h]
            if not np.isfinite(x):
                return None
            p[i, h] = half * (min(max(x, -1.0), 1.0) + 1.0)
    return p


@njit(cache=True)
def _day_figures(dbar, tariff, kwh_per_wh, kg_co2_per_kwh, d_hat_wh, penalty_lambda, reward_kind):
    """Per day (N,): the office's kWh, $, kg CO2; whether the penalty applied; the reward.

    With dbar the mean worker's demand (Wh), the office's day is kwh_per_wh * sum(dbar) kWh and
    kwh_per_wh * (dbar . g) $. The controller's reward:
      log_cost_regularized: r = -log(dbar . g) - lambda 1[sum(dbar) < d_hat]
      log_cost:             r = -log(dbar . g)
      neg_cost:             r = -cost ($ for the office's day)
    """
    n = dbar.shape[0]
    energy, cost, co2 = np.empty(n), np.empty(n), np.empty(n)
    penalty, reward = np.empty(n, dtype=np.bool_), np.empty(n)
    for i in range(n):
        day_wh, priced_wh = 0.0, 0.0
        g = i if tariff.shape[0] > 1 else 0  # tariff (N, 10) per day, or (1, 10) for all
        for h in range(dbar.shape[1]):
            day_wh += dbar[i, h]
            priced_wh += dbar[i, h] * tariff[g, h]
        energy[i] = kwh_per_wh * day_wh
        cost[i] = kwh_per_wh * priced_wh
        co2[i] = energy[i] * kg_co2_per_kwh
        penalty[i] = day_wh < d_hat_wh
        if reward_kind == 2:
            reward[i] = -cost[i]
        else:
            reward[i] = -np.log(priced_wh)
            if reward_kind == 0 and penalty[i]:
                reward[i] -= penalty_lambda
    return energy, cost, co2, penalty, reward


class Office:
    """A scenario's workers and tariff, evaluated on batches of days."""

    def __init__(self, scenario: Scenario) -> None:
        self.scenario = scenario
        self.workers: Workers = make_workers(scenario)
        self._respond = response_fn(scenario)
        self._half_points = scenario.points_max / 2.0
        self._person_rows = self.workers.person_rows(scenario.people)
        # The tariff of every day when the office has one (a catalogue of one profile too).
        catalogue = scenario.tariff_catalogue
        self._tariff = catalogue[:1] if len(catalogue) == 1 else None
        self._figure_args = (
            scenario.billed_people / 1000.0,  # the mean worker's Wh -> the office's kWh
            scenario.kg_co2_per_kwh,
            scenario.d_hat_wh,
            scenario.penalty_lambda,
            REWARDS[scenario.reward],
        )

    def points_from_action(self, action: np.ndarray) -> np.ndarray:
        """Points p = points_max / 2 (a + 1), after clipping a to [-1, 1]; NaN/inf is an error."""
        a = np.asarray(action, dtype=np.float64)
        if a.ndim != 2 or a.shape[1] != HOURS:
            raise ConfigError(f"action: expected shape (N, {HOURS}) (got {a.shape})")
        p = _points(a, self._half_points)
        if p is None:
            raise ConfigError("action: contains NaN or inf; actions must be finite numbers in [-1, 1]")
        return p

    def mean_demand(self, points: np.ndarray, rng: np.random.Generator | None = None) -> np.ndarray:
        """The mean worker's demand (N, 10) in Wh for points (N, 10): in a noisy office the
        expected one, or with `rng` one realized draw per day."""
        d = self._respond(points, self.workers)
        noise = self.scenario.noise
        if noise is not None and rng is not None:
            return self.realized_mean(d, rng)
        if d.shape[1] == 1:  # identical workers: the mean worker is the one row
            dbar = d[:, 0, :]
        elif self.workers.groups:  # the mixed office: hundreds of rows, one compiled pass
            dbar = weighted_mean(d, self.workers.weight)
        else:
            dbar = np.einsum("u,nuh->nh", self.workers.weight, d)
        if noise is None:
            return dbar
        q = noise.ignore_probability
        return (1.0 - q) * dbar + q * self.baseline_mean()[None, :]

    def realized_mean(self, d: np.ndarray, rng: np.random.Generator) -> np.ndarray:
        """One realized day per row of d (N, U, 10): who ignores the points, then hourly noise."""
        noise, n, people = self.scenario.noise, d.shape[0], self.scenario.people
        ignore = rng.random((n, people)) < noise.ignore_probability
        z = rng.standard_normal((n, people, HOURS))
        scale = np.exp(noise.sigma * z - 0.5 * noise.sigma**2)
        return noisy_mean(d, self.workers.baseline, self._person_rows, ignore, scale)

    def baseline_mean(self) -> np.ndarray:
        """The mean worker's baseline (10,) Wh: Flat's demand (and its expectation when noisy)."""
        return self.workers.weight @ self.workers.baseline

    def evaluate(
        self,
        points: np.ndarray,
        rng: np.random.Generator | None = None,
        tariff: np.ndarray | None = None,
    ) -> DayOutcome:
        """Outcomes of days with the given points (N, 10) or (10,); `rng`: realized noisy days;
        `tariff`: the days' tariffs (N, 10) or (10,), required when the office has a catalogue."""
        p = np.asarray(points, dtype=np.float64)
        if p.ndim == 1:
            p = p[None, :]
        return self.outcome(p, self.mean_demand(p, rng), tariff)

    def baseline_day(self, tariff: np.ndarray | None = None) -> DayOutcome:
        """The day with no demand response at all (Flat): every worker at baseline, no points."""
        dbar = self.baseline_mean()[None, :]
        return self.outcome(np.full_like(dbar, np.nan), dbar, tariff)

    def outcome(self, p: np.ndarray, dbar: np.ndarray, tariff: np.ndarray | None = None) -> DayOutcome:
        """Money, energy, carbon and reward of days whose mean demand is dbar (N, 10)."""
        if tariff is None:
            if self._tariff is None:
                raise ConfigError(f"scenario {self.scenario.name!r}: its tariff changes by day; give each day's tariff")
            g = self._tariff
        else:
            g = np.ascontiguousarray(np.atleast_2d(np.asarray(tariff, dtype=np.float64)))
            if g.shape[1] != HOURS or g.shape[0] not in (1, dbar.shape[0]):
                raise ConfigError(f"tariff: expected shape (10,), (1, 10) or ({dbar.shape[0]}, 10) (got {g.shape})")
        energy, cost, co2, penalty, reward = _day_figures(dbar, g, *self._figure_args)
        return DayOutcome(p, dbar, energy, cost, co2, penalty, reward)

    def cost_per_day(self, points: np.ndarray, tariff: np.ndarray | None = None) -> np.ndarray:
        """$ per day for points (N, 10): the oracle's objective (the expected cost when noisy)."""
        return self.evaluate(points, tariff=tariff).cost_usd
