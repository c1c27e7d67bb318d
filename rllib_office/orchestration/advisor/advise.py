"""The day's routine of the advisor: the new days of the building's meter log appended to its
state, its controller refit on them, and tomorrow's points, with the predicted bill beside TOU's.

The controller is the protocol's: built from the state's experiment by the registry
(rllib_office.orchestration.training.controllers), a day-by-day controller
(control.day_loop.DayLoop) whose target office is swapped for a `MeteredOffice`, which replays
the logged outcome of each day. Each logged day is then one `DayLoop.deploy_day`: the policy
decides the day from its observation (the day's prices), is handed the building's outcome and
learns (a search tells its study the bill; the model-predictive planner refits its ensemble
when due), exactly as in a protocol run of the same seed. Tomorrow's advice is the policy's
next day on tomorrow's prices, taken after the state is saved (a decided day cannot be saved:
the next run decides it again from the same state, to the same points).

The predicted bill: where the policy has an online ensemble (model_predictive, screened_policy),
each member's bill of the advised points and of TOU's under tomorrow's tariff (the interval is
the members' range: where the models disagree), and the screen's bound; otherwise the logged
days of the same points and prices (their mean and range), or none for points never deployed.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from rllib_office.control.day_loop import DayLoop
from rllib_office.control.meter_log import (
    KWH,
    POINTS,
    PRICES,
    MeterDays,
    catalogue_profiles,
    read_day_log,
    tomorrow_tariff,
)
from rllib_office.control.metered_office import MeteredOffice
from rllib_office.errors import ConfigError
from rllib_office.orchestration.advisor.state import AdvisorState, load_experiment_of, load_state, save_state
from rllib_office.orchestration.config.experiment import NO_SAC_KINDS, Experiment
from rllib_office.sim.baselines import tou_action

DEPLOYED_TOLERANCE = 1e-6  # points: a logged day further from the advice is reported; the same points within it
# What each role of the seam's `Deploy` means to the building manager.
WHY = {
    "candidate": "a new point the search explores (its bill is told to the search)",
    "recheck": "a promising point billed again before it may become the incumbent",
    "commit": "the incumbent: the lowest mean bill so far among points billed enough days",
    "explore": "before the ensemble's first fit: TOU's points, perturbed, so the first fit sees varied days",
    "plan": "the plan passed the screen: its pessimistic saving over TOU is at least zero",
    "mean_plan": "the exploring plan failed the screen; the members' mean plan passed it",
    "tou": "no plan passed the screen: TOU's points",
    "unscreened": "before the ensemble's first fit the screen has no model yet: the trained policy's deterministic "
    "action, unscreened (TOU's points the next day, so the first fit sees both)",
    "first_days_tou": "before the ensemble's first fit the screen has no model yet: TOU's points, every other day, "
    "so the first fit sees both the policy's points and TOU's",
    "policy": "the trained policy's deterministic action passed the screen: its pessimistic saving over TOU is at "
    "least zero",
    "screened_out": "the trained policy's deterministic action failed the screen (its pessimistic saving over TOU is "
    "below zero): TOU's points",
}


def check_advisable(exp: Experiment) -> None:
    """The advisor drives day-by-day controllers (the registry's DayLoop kinds); refused before
    anything is built (a SAC kind would start Ray)."""
    if exp.kind not in NO_SAC_KINDS:
        raise ConfigError(
            f"experiment {exp.name!r}: kind {exp.kind!r} is an RLlib SAC run; the advisor drives the day-by-day "
            f"kinds ({', '.join(NO_SAC_KINDS)}); a trained SAC policy is advised as kind 'screened_policy' with "
            "init_from: its run, checkpoint or bundle"
        )


@dataclass(frozen=True)
class Bill:
    """A predicted bill ($/day): its mean and interval, and what it was predicted from."""

    mean: float
    low: float
    high: float
    source: str  # "ensemble (K members)" or "N logged days"

    @classmethod
    def of(cls, bills: np.ndarray, source: str) -> Bill:
        return cls(float(np.mean(bills)), float(np.min(bills)), float(np.max(bills)), source)

    def text(self) -> str:
        return f"${self.mean:.2f}/day [{self.low:.2f}, {self.high:.2f}] ({self.source})"


@dataclass(frozen=True)
class Advice:
    """Tomorrow's points and why (see the module doc)."""

    day: int  # tomorrow's index among the controller's days (the accepted days before it)
    after: str | None  # the last accepted day's date
    new_days: int  # days this run appended
    prices: list[float]
    points: list[float]
    role: str
    why: str
    bill: Bill | None
    tou_points: list[float]
    tou_bill: Bill | None
    screen_bound_usd: float | None  # the screen's pessimistic bound of the saving over TOU (<= 0 passes)
    deviations: list[str] = field(default_factory=list)  # logged days deployed otherwise than advised

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)

    def text(self) -> str:
        after = f" (after {self.after})" if self.after else ""
        lines = [
            f"accepted {self.new_days} new day(s); tomorrow is day {self.day}{after}",
            "tomorrow's points (08-17): " + " ".join(f"{p:.2f}" for p in self.points),
            "TOU's points:              " + " ".join(f"{p:.2f}" for p in self.tou_points),
            "predicted bill: " + (self.bill.text() if self.bill else "none (points not deployed before)"),
            "TOU's bill:     " + (self.tou_bill.text() if self.tou_bill else "none (TOU not deployed before)"),
        ]
        bound = "" if self.screen_bound_usd is None else f" (screen bound ${self.screen_bound_usd:+.2f}/day)"
        lines.append(f"why: {self.role}: {self.why}{bound}")
        lines += [f"note: {d}" for d in self.deviations]
        return "\n".join(lines)


class Advisor:
    """A state folder's controller, ready to take logged days and to advise (see the module doc)."""

    def __init__(self, folder: str | Path) -> None:
        self.folder = Path(folder)
        self.exp = load_experiment_of(self.folder)
        check_advisable(self.exp)
        self.scenario = self.exp.office
        self.state: AdvisorState = load_state(self.folder)
        self.loop = self._controller()
        self.office = MeteredOffice(self.scenario)
        self.loop.env.close()
        self.loop.env = self.office  # the target office: the building's logged days
        if self.state.loop is not None:
            self.loop.set_state(self.state.loop)
        self.deviations: list[str] = []
        self.new_days = 0

    def _controller(self) -> DayLoop:
        from rllib_office.orchestration.training.controllers import build_controller
        from rllib_office.orchestration.training.resolve import resolve

        controller = build_controller(resolve(self.exp))
        if not isinstance(controller, DayLoop):
            controller.stop()
            raise ConfigError(f"experiment {self.exp.name!r}: kind {self.exp.kind!r} is not a day-by-day controller")
        return controller

    @property
    def days(self) -> MeterDays:
        return self.state.days

    def new_rows(self, logged: MeterDays, path: str | Path) -> MeterDays:
        """The log's days after the accepted ones; a row of an accepted date must be that day
        as accepted (a log keeps every accepted day as it was), and none may come between."""
        accepted = self.state.days
        index = {d: i for i, d in enumerate(accepted.dates)}
        last = accepted.dates[-1] if len(accepted) else None
        start = 0
        while start < len(logged) and last is not None and logged.dates[start] <= last:
            day, row = logged.dates[start], start + 1
            i = index.get(day)
            if i is None:
                raise ConfigError(
                    f"{path}: row {row}, column date: {day} is before the last accepted day {last} and was never "
                    "accepted (days are appended in order)"
                )
            for cols, new, old in (
                (POINTS, logged.points, accepted.points),
                (KWH, logged.kwh, accepted.kwh),
                (PRICES, logged.prices, accepted.prices),
            ):
                differs = np.flatnonzero(new[start] != old[i])
                if len(differs):
                    h = int(differs[0])
                    raise ConfigError(
                        f"{path}: row {row}, column {cols[h]}: {new[start, h]!r} differs from day {day} as accepted "
                        f"({old[i, h]!r}); an accepted day is kept as it was"
                    )
            start += 1
        return logged.rows(start)

    def accept(self, logged: MeterDays, path: str | Path) -> int:
        """Append the log's new days (in memory): each one deployed through the loop on the
        office's logged outcome. Returns how many; `save` writes them."""
        new = self.new_rows(logged, path)
        profiles = catalogue_profiles(new.prices, self.scenario, path, first_row=len(logged) - len(new) + 1)
        per = self.loop.schedule.days_per_iteration
        for i in range(len(new)):
            self.office.expect(new.prices[i], int(profiles[i]))
            self.office.replay(new.points[i], new.kwh[i])
            self.loop.iteration = len(self.loop.day_log) // per  # the protocol's iteration of this day
            self.loop.deploy_day()
            gap = float(np.abs(self.office.advised_points - new.points[i]).max())
            if gap > DEPLOYED_TOLERANCE:
                self.deviations.append(
                    f"{new.dates[i]}: the points deployed differ from the advice by up to {gap:.3g} points; the "
                    "controller learned from the day as logged"
                )
        self.state = AdvisorState(self.state.days.plus(new), self.state.loop)
        self.new_days += len(new)
        return len(new)

    def save(self) -> None:
        """The accepted days and the controller's state after them, in one atomic write."""
        self.state = AdvisorState(self.state.days, self.loop.get_state())
        save_state(self.folder, self.state)

    def tomorrow(self, prices: list[float] | None) -> tuple[np.ndarray, int]:
        """Tomorrow's tariff (checked) and its catalogue profile."""
        g = tomorrow_tariff(prices, self.scenario)
        try:
            profile = int(catalogue_profiles(g, self.scenario, "--prices")[0])
        except ConfigError:
            raise ConfigError(
                f"--prices: {g.tolist()} is none of the tariff profiles of office {self.scenario.name!r}"
            ) from None
        return g, profile

    def advise(self, tariff: np.ndarray, profile: int) -> Advice:
        """Tomorrow's points from the policy as it stands (call after `save`: it opens the day)."""
        self.office.expect(tariff, profile)
        policy = self.loop.policy
        d = policy.next_day(self.office.observation())
        office = self.office.office
        points = office.points_from_action(np.asarray(d.action, np.float32)[None, :])[0]
        tou = np.asarray(tou_action(self.scenario, tariff), np.float64)
        tou_points = office.points_from_action(np.asarray(tou, np.float32)[None, :])[0]
        bill, tou_bill, bound = self._forecast(
            policy, np.asarray(d.action, np.float64), tou, points, tou_points, tariff
        )
        days = self.state.days
        return Advice(
            day=len(self.loop.day_log),
            after=days.dates[-1] if len(days) else None,
            new_days=self.new_days,
            prices=tariff.tolist(),
            points=points.tolist(),
            role=d.role,
            why=WHY.get(d.role, d.role),
            bill=bill,
            tou_points=tou_points.tolist(),
            tou_bill=tou_bill,
            screen_bound_usd=bound,
            deviations=list(self.deviations),
        )

    def _forecast(
        self, policy: Any, action: np.ndarray, tou: np.ndarray, points: np.ndarray, tou_points: np.ndarray,
        tariff: np.ndarray,
    ) -> tuple[Bill | None, Bill | None, float | None]:  # fmt: skip
        online = getattr(policy, "online", None)
        if hasattr(policy, "member_bills") and online is not None and online.fitted:
            bills = policy.member_bills(np.stack([action, tou]), tariff)  # (K, 2)
            source = f"ensemble of {bills.shape[0]} members"
            # TOU's points against themselves bound nothing (0 by construction): no bound then
            bound = None if np.array_equal(action, tou) else float(policy.screen.bounds(bills[:, :1], bills[:, 1])[0])
            return Bill.of(bills[:, 0], source), Bill.of(bills[:, 1], source), bound
        return self._logged_bill(points, tariff), self._logged_bill(tou_points, tariff), None

    def _logged_bill(self, points: np.ndarray, tariff: np.ndarray) -> Bill | None:
        """The bills of the accepted days that deployed these points under this tariff."""
        days = self.state.days
        if not len(days):
            return None
        same = (np.abs(days.points - points).max(axis=1) <= DEPLOYED_TOLERANCE) & (
            np.abs(days.prices - tariff).max(axis=1) <= 1e-9
        )
        if not same.any():
            return None
        o = self.office.office
        demand = days.kwh[same] / (self.scenario.billed_people / 1000.0)
        bills = o.outcome(days.points[same], demand, days.prices[same]).cost_usd
        return Bill.of(bills, f"{int(same.sum())} logged day(s)")


def run_advice(folder: str | Path, log: str | Path | None, prices: list[float] | None) -> Advice:
    """The day's routine (the module doc): everything checked first, then the new days appended
    and saved in one atomic write, then tomorrow's advice."""
    advisor = Advisor(folder)
    tariff, profile = advisor.tomorrow(prices)
    if log is not None:
        logged = read_day_log(log, advisor.scenario)
        if advisor.accept(logged, log):
            advisor.save()
    return advisor.advise(tariff, profile)
