"""How workers respond to a day's points: the paper's text models and the 2021 code's variants.

Every model maps points `p` (N, 10) and the workers' baselines `b` (U, 10) to demand (N, U, 10)
in Wh per worker per hour. Each is one numba kernel looping over days and distinct workers, so
one implementation serves a single env step (a few microseconds) and the oracle's millions of
days alike. Floors and ceilings are per worker: `d_min = min(b) + f_floor (max(b) - min(b))`.
The equations and tie rules are those of docs/simulator.md.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from numba import njit

from rllib_office.sim.scenario import HOURS, CurtailShiftParams, Scenario


@dataclass(frozen=True)
class Workers:
    """The office's distinct workers: baselines (U, 10), floors and ceilings (U,), weights (U,).

    Identical workers collapse to one row whose weight is their share, so 500 identical
    people cost as much to simulate as one.
    """

    baseline: np.ndarray
    floor: np.ndarray
    ceiling: np.ndarray
    weight: np.ndarray
    # A mixed office only: each row's multiplier (U,), and per response type its rows (a slice)
    # and those rows as Workers, built once so a step does not slice.
    multiplier: np.ndarray | None = None
    groups: tuple[tuple[str, slice, Workers], ...] = ()

    def person_rows(self, people: int) -> np.ndarray:
        """(people,) the row of each person: all row 0 when identical workers share one row."""
        return np.zeros(people, dtype=np.int64) if self.baseline.shape[0] == 1 else np.arange(people)


def make_workers(scenario: Scenario) -> Workers:
    """Draw the office's workers (a lognormal scale of the baseline each when heterogeneous).

    A mixed office (one row per worker) then draws each worker's multiplier from the same
    generator, after the baselines, so its baselines are those of the same unmixed office.
    """
    base = scenario.baseline[None, :].copy()
    rng = np.random.default_rng(scenario.people_seed)
    if scenario.heterogeneity_sd > 0:
        sd = scenario.heterogeneity_sd
        base = base * rng.lognormal(mean=-0.5 * sd**2, sigma=sd, size=(scenario.people, 1))
    multiplier = None
    if scenario.mix is not None:
        base = np.broadcast_to(base, (scenario.people, HOURS)).copy()
        multiplier = rng.uniform(scenario.mix.multiplier_low, scenario.mix.multiplier_high, scenario.people)
    lo, hi = base.min(axis=1), base.max(axis=1)
    w = Workers(
        baseline=base,
        floor=lo + scenario.floor_fraction * (hi - lo),
        ceiling=lo + scenario.ceiling_fraction * (hi - lo),
        weight=np.full(base.shape[0], 1.0 / base.shape[0]),
        multiplier=multiplier,
    )
    if scenario.mix is None:
        return w
    start, groups = 0, []
    for name, n in scenario.mix.counts(scenario.people).items():
        if n == 0:
            continue
        rows = slice(start, start + n)
        groups.append(
            (name, rows, Workers(w.baseline[rows], w.floor[rows], w.ceiling[rows], w.weight[rows], multiplier[rows]))
        )
        start += n
    return Workers(w.baseline, w.floor, w.ceiling, w.weight, multiplier, tuple(groups))


# -- deterministic models ------------------------------------------------------------------------
# `kind` selects the effect; 0-2 are the paper's (clipped), 3-5 the 2021 code's (rescaled).
_LINEAR, _SINUSOIDAL, _THRESHOLD_EXP, _LINEAR_2021, _SINUSOIDAL_2021, _THRESHOLD_EXP_2021 = range(6)


@njit(cache=True)
def _effect(kind: int, p: np.ndarray, m: float) -> np.ndarray:
    """The points' effect on one day (10,): what a worker takes off the baseline."""
    e = np.empty(p.shape[0])
    for h in range(p.shape[0]):
        if kind == _LINEAR or kind == _LINEAR_2021:
            e[h] = m * p[h]
        elif kind == _SINUSOIDAL:
            e[h] = m * np.sin(p[h])
        elif kind == _SINUSOIDAL_2021:
            e[h] = m * np.sin(np.pi * p[h])
        elif kind == _THRESHOLD_EXP:
            e[h] = np.exp(p[h]) if p[h] > 5.0 else 0.0
        else:  # _THRESHOLD_EXP_2021: m^3 p^2, kept only in hours above its own mean
            e[h] = m**3 * p[h] ** 2
    if kind == _THRESHOLD_EXP_2021:
        mean = e.mean()
        for h in range(p.shape[0]):
            if not e[h] > mean:
                e[h] = 0.0
    return e


@njit(cache=True)
def _deterministic(kind, p, b, floor, ceiling, m):
    """Paper text: d = clip(b - effect, d_min, d_max). 2021 code: o = b - effect mapped
    affinely so min(o) -> d_min and max(o) -> d_max (a constant o maps to d_min)."""
    n, u, hours = p.shape[0], b.shape[0], p.shape[1]
    out = np.empty((n, u, hours))
    for i in range(n):
        e = _effect(kind, p[i], m)
        for j in range(u):
            o = b[j] - e
            if kind < _LINEAR_2021:
                out[i, j] = np.minimum(np.maximum(o, floor[j]), ceiling[j])
            else:
                lo, hi = o.min(), o.max()
                span = hi - lo
                for h in range(hours):
                    unit = (o[h] - lo) / span if span > 0 else 0.0
                    out[i, j, h] = floor[j] + unit * (ceiling[j] - floor[j])
    return out


@njit(cache=True)
def _deterministic_each(kind, p, b, floor, ceiling, m):
    """`_deterministic` with a multiplier per worker m (U,): the mixed office's workers.

    The effect is a worker's scale times one shape per day (m for linear and sinusoidal, m^3 for
    threshold_exp_2021, whose above-its-mean mask does not depend on m > 0), so each day's shape
    is computed once for all workers.
    """
    n, u, hours = p.shape[0], b.shape[0], p.shape[1]
    out = np.empty((n, u, hours))
    o = np.empty(hours)
    for i in range(n):
        shape = _effect(kind, p[i], 1.0)
        for j in range(u):
            if kind == _THRESHOLD_EXP:
                scale = 1.0
            elif kind == _THRESHOLD_EXP_2021:
                scale = m[j] ** 3
            else:
                scale = m[j]
            lo, hi = np.inf, -np.inf
            for h in range(hours):
                o[h] = b[j, h] - scale * shape[h]
                lo, hi = min(lo, o[h]), max(hi, o[h])
            if kind < _LINEAR_2021:
                for h in range(hours):
                    out[i, j, h] = min(max(o[h], floor[j]), ceiling[j])
            else:
                span = hi - lo
                for h in range(hours):
                    unit = (o[h] - lo) / span if span > 0 else 0.0
                    out[i, j, h] = floor[j] + unit * (ceiling[j] - floor[j])
    return out


@njit(cache=True)
def weighted_mean(d, weight):
    """sum_u weight[u] d[:, u, :] (N, 10): the mean worker of many distinct ones, in one pass."""
    n, u, hours = d.shape
    out = np.zeros((n, hours))
    for i in range(n):
        for j in range(u):
            for h in range(hours):
                out[i, h] += weight[j] * d[i, j, h]
    return out


@njit(cache=True)
def noisy_mean(d, b, rows, ignore, scale):
    """The realized mean worker (N, 10): person j is its row's response d (N, U, 10), or its
    baseline b (U, 10) on a day it ignores the points; times its hourly noise scale (N, P, 10)."""
    n, people, hours = ignore.shape[0], ignore.shape[1], d.shape[2]
    out = np.zeros((n, hours))
    for i in range(n):
        for j in range(people):
            r = rows[j]
            for h in range(hours):
                x = b[r, h] if ignore[i, j] else d[i, r, h]
                out[i, h] += scale[i, j, h] * x
        for h in range(hours):
            out[i, h] /= people
    return out


# -- curtail and shift ---------------------------------------------------------------------------
def window_table(window: int, nearest_first: bool) -> np.ndarray:
    """(10, 2 window + 1): each hour's window, padded by repeating its last entry.

    nearest_first orders each row by distance to t, then earlier hour (the paper's tie rule);
    otherwise rows run lo..hi (the 2021 code's `lo + argmin`). Taking the first strict minimum
    along a row applies the rule; the padding never changes the winner.
    """
    width = 2 * window + 1
    table = np.empty((HOURS, width), dtype=np.int64)
    for t in range(HOURS):
        hours = np.arange(max(t - window, 0), min(t + window, HOURS - 1) + 1)
        if nearest_first:
            hours = hours[np.lexsort((hours, np.abs(hours - t)))]
        table[t] = np.concatenate([hours, np.repeat(hours[-1:], width - len(hours))])
    return table


@njit(cache=True)
def _curtail_shift(p, b, fixed, curtail, shift, curtail_hours, table, paper):
    """d[h] = b[h] (fixed + curtail keep[h]) + shift sum_t b[t] 1[target(t) = h].

    paper: curtail the `curtail_hours` highest-points hours among those strictly above the day's
    minimum (stable: ties to the earlier hour); hour t's shiftable part moves to its window's
    lowest-points hour only if that is strictly below p_t.
    2021 code: curtail the `curtail_hours` lowest-points hours (stable); shift to the window's
    first minimum, even on a tie with p_t.
    """
    n, u, hours = p.shape[0], b.shape[0], p.shape[1]
    out = np.empty((n, u, hours))
    keep = np.empty(hours)
    target = np.empty(hours, dtype=np.int64)
    for i in range(n):
        pi = p[i]
        keep[:] = 1.0
        low = pi.min()
        for _ in range(curtail_hours):
            # the next hour by points (highest for the paper, lowest for 2021), earlier on ties
            pick = -1
            for h in range(hours):
                if keep[h] == 0.0 or (paper and not pi[h] > low):
                    continue
                if pick < 0 or (pi[h] > pi[pick] if paper else pi[h] < pi[pick]):
                    pick = h
            if pick < 0:
                break
            keep[pick] = 0.0
        for t in range(hours):
            best = table[t, 0]
            for c in range(1, table.shape[1]):
                if pi[table[t, c]] < pi[best]:
                    best = table[t, c]
            target[t] = best if (not paper or pi[best] < pi[t]) else t
        for j in range(u):
            for h in range(hours):
                out[i, j, h] = b[j, h] * (fixed + curtail * keep[h])
            for t in range(hours):
                out[i, j, target[t]] += shift * b[j, t]
    return out


ResponseFn = Callable[[np.ndarray, Workers], np.ndarray]

# Models whose demand depends only on the order of the points (the oracle searches orderings).
ORDER_ONLY = frozenset({"curtail_shift", "curtail_shift_2021"})
_DETERMINISTIC_KIND = {
    "linear": _LINEAR,
    "sinusoidal": _SINUSOIDAL,
    "threshold_exp": _THRESHOLD_EXP,
    "linear_2021": _LINEAR_2021,
    "sinusoidal_2021": _SINUSOIDAL_2021,
    "threshold_exp_2021": _THRESHOLD_EXP_2021,
}
DETERMINISTIC = frozenset(_DETERMINISTIC_KIND)


def _single_fn(name: str, params: object, per_worker: bool) -> ResponseFn:
    """One response model, its parameters bound; per_worker: the multipliers are the workers'."""
    if isinstance(params, CurtailShiftParams):
        table = window_table(params.shift_window, nearest_first=name == "curtail_shift")
        c, paper = params, name == "curtail_shift"
        return lambda p, w: _curtail_shift(p, w.baseline, c.fixed, c.curtail, c.shift, c.curtail_hours, table, paper)
    kind = _DETERMINISTIC_KIND[name]
    if per_worker:
        return lambda p, w: _deterministic_each(kind, p, w.baseline, w.floor, w.ceiling, w.multiplier)
    m = float(getattr(params, "multiplier", 0.0))
    return lambda p, w: _deterministic(kind, p, w.baseline, w.floor, w.ceiling, m)


def _mixed_fn(scenario: Scenario) -> ResponseFn:
    """The mixed office: each type's rows by its model (curtail_shift parameters from `responses`)."""
    fns = {name: _single_fn(name, getattr(scenario.responses, name), True) for name in scenario.mix.shares}

    def respond_mixed(p: np.ndarray, w: Workers) -> np.ndarray:
        out = np.empty((p.shape[0], w.baseline.shape[0], HOURS))
        for name, rows, sub in w.groups:
            out[:, rows] = fns[name](p, sub)
        return out

    return respond_mixed


def response_fn(scenario: Scenario) -> ResponseFn:
    """The active response model of a scenario, its parameters bound: (p, workers) -> demand."""
    if scenario.response == "mixed":
        return _mixed_fn(scenario)
    return _single_fn(scenario.response, scenario.response_params, per_worker=False)
