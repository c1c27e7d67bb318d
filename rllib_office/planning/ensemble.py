"""The online planning ensemble: K bootstrapped planning models, refit on the run's own real days.

No up-front data: the run's real days (what the controller deployed, and what the office did)
are added as they come; once `first_fit_days` are in, and then every `refit_every_days` more,
the K members are refit on ALL the days so far, each on its own bootstrap resample (n days
drawn with replacement), stopping on its out-of-bag days (the days its resample left out: they
pick the epoch as `heldout_days` do in `fit`). The ensemble predicts the members' mean.

The tracked error, the honest measure of how good it is: at each refit, the days that arrived
since the previous fit are first predicted by the ensemble as it stands (fit on older days
only), and only then enter the fit. One `ErrorRecord` per refit after the first, in the units
of `prediction.prediction_errors` (Wh per hour, $ per day), beside the constant baseline that predicts
the fitted days' mean demand. Every real day after the first fit is scored exactly once, before
any member has seen it.

Pure torch and numpy (never ray), and torch only where a member is fit or scored: the members
are kept as numpy states (`PlanningModel.get_state`) and rebuilt as torch models when one is
needed (`ensemble`), so a restored ensemble that only predicts (`stacked`, the planner's path)
never imports torch. Deterministic: member k of fit j draws its resample and its initial
weights from the stream [seed, j, k] of the members' config seed.
"""

from __future__ import annotations

import copy
import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from rllib_office.config_files import ConfigModel
from rllib_office.planning.config import PlanningModelConfig
from rllib_office.planning.day_results import FITS, TRACKED_ERROR
from rllib_office.planning.prediction import StackedMembers, office_of, prediction_errors
from rllib_office.sim.office import Office
from rllib_office.sim.scenario import HOURS

if TYPE_CHECKING:
    from rllib_office.planning.model import PlanningModel

_ENSEMBLE_STREAM = 3  # beside fit's data, split and test streams of the same seed
ERRORS_FILE = "errors.json"  # the tracked-error records, beside the members of a saved ensemble


class EnsembleConfig(ConfigModel):
    """K members of the planning model (`member`: its network, optimizer and office), refit when."""

    member: PlanningModelConfig
    members: int = Field(ge=1)
    first_fit_days: int = Field(ge=2)
    refit_every_days: int = Field(ge=1)
    warm_start: bool


class PlanningEnsemble:
    """K planning models fit on the same days; predicts their mean (what `PlanningEnv` needs:
    `config` for the office, `predict` for the demand)."""

    def __init__(self, members: list[PlanningModel]) -> None:
        if not members:
            raise ValueError("an ensemble needs at least one member")
        self.members = members

    @property
    def config(self) -> PlanningModelConfig:
        return self.members[0].config

    def predict_all(self, points: np.ndarray) -> np.ndarray:
        """Each member's demand (K, N, 10) in Wh."""
        return np.stack([m.predict(points) for m in self.members])

    def predict(self, points: np.ndarray) -> np.ndarray:
        """The members' mean demand (N, 10) in Wh."""
        return self.predict_all(points).mean(axis=0)

    def cost_spread(self, office: Office, points: np.ndarray, tariff: np.ndarray | None = None) -> np.ndarray:
        """The members' disagreement on each day's bill: the sd over members of its $ (N,);
        `tariff`: each day's (N, 10), in an office whose tariff changes by day."""
        costs = np.stack([office.outcome(points, d, tariff).cost_usd for d in self.predict_all(points)])
        return costs.std(axis=0)

    def get_state(self) -> list[dict[str, Any]]:
        return [m.get_state() for m in self.members]

    @classmethod
    def from_state(cls, state: list[dict[str, Any]]) -> PlanningEnsemble:
        from rllib_office.planning.model import PlanningModel  # torch: only where models are used

        return cls([PlanningModel.from_state(s) for s in state])


class ErrorRecord(BaseModel):
    """The ensemble's error on the days [day_from, day_to) before they entered its fit."""

    model_config = ConfigDict(frozen=True)

    fit: int  # the fit that scored them (the ensemble of fit - 1 predicted them); fits count from 1
    day_from: int
    day_to: int
    fit_days: int  # days the scoring ensemble had been fit on (all before day_from)
    mae_wh: float
    rmse_wh: float
    usd_per_day_mae: float
    constant_usd_per_day_mae: float


class OnlineEnsemble:
    """The run's real days, the ensemble fit on them, and its tracked error (see the module doc)."""

    def __init__(self, config: EnsembleConfig) -> None:
        self.config = config
        self.office = office_of(config.member)
        self.points = np.zeros((0, HOURS))
        self.demand = np.zeros((0, HOURS))
        self.profiles = np.zeros(0, np.int64)  # each day's tariff in the catalogue (0 for a fixed tariff)
        self._states: list[dict[str, Any]] | None = None  # the members' states (numpy weights)
        self._models: PlanningEnsemble | None = None  # the members as torch models, built when needed
        self._stacked: StackedMembers | None = None  # the members' numpy predictor, made once per fit
        self.fits = 0
        self.fitted_days = 0  # days the current ensemble was fit on (the first fitted_days of the data)
        self.errors: list[ErrorRecord] = []

    @property
    def fitted(self) -> bool:
        """Whether there are members (a first fit was made); asks no torch."""
        return self._states is not None or self._models is not None

    @property
    def ensemble(self) -> PlanningEnsemble | None:
        """The members as torch models (None before the first fit): built from their states the
        first time they are asked for after a restore (this imports torch)."""
        if self._models is None and self._states is not None:
            self._models = PlanningEnsemble.from_state(self._states)
        return self._models

    @ensemble.setter
    def ensemble(self, ensemble: PlanningEnsemble | None) -> None:
        self._models, self._states, self._stacked = ensemble, None, None

    def member_states(self) -> list[dict[str, Any]] | None:
        """The members' states (numpy weights), None before the first fit."""
        if self._states is None and self._models is not None:
            self._states = self._models.get_state()
        return self._states

    def stacked(self) -> StackedMembers:
        """The members' numpy predictor (`prediction.StackedMembers`), made once per fit: what a
        planner predicts with, without torch."""
        if self._stacked is None:  # cleared whenever the members change (the `ensemble` setter)
            states = self.member_states()
            if states is None:
                raise ValueError("the ensemble has no members before its first fit")
            self._stacked = StackedMembers.from_states(states, self.config.member)
        return self._stacked

    @property
    def tracked_error(self) -> float | None:
        """$ per day, mean absolute, on the newest scored days (None before any were scored)."""
        return self.errors[-1].usd_per_day_mae if self.errors else None

    def due(self) -> bool:
        """Whether the days in now call for a fit (the first, or `refit_every_days` since the last)."""
        n = len(self.points)
        if not self.fitted:
            return n >= self.config.first_fit_days
        return n - self.fitted_days >= self.config.refit_every_days

    def add_outcome(self, outcome: Mapping[str, Any], refit: bool = False) -> list[ErrorRecord]:
        """One real day from the office's outcome of it (a day loop's `observe`): its points, mean
        demand and tariff profile (0 where the office has one tariff); `refit`: fit now, due or not
        (once there are members)."""
        points = np.asarray(outcome["points"], np.float64)[None, :]
        demand = np.asarray(outcome["demand_wh"], np.float64)[None, :]
        return self.add(points, demand, np.array([int(outcome.get("profile", 0))]), refit)

    def metrics(self) -> dict[str, float]:
        """Its fits and its tracked error ($/day; NaN before any day is scored), as results."""
        err = self.tracked_error
        return {FITS: float(self.fits), TRACKED_ERROR: math.nan if err is None else float(err)}

    def add(
        self, points: np.ndarray, demand_wh: np.ndarray, profiles: np.ndarray | None = None, refit: bool = False
    ) -> list[ErrorRecord]:
        """Real days (points, mean demand, the index of each day's tariff in the office's catalogue:
        what its bill is scored with); when a fit is due (or `refit` asks for one once there are
        members), the newest days are scored by the ensemble as it stands, then every member is
        refit on all days. Returns the new records."""
        points = np.asarray(points, np.float64).reshape(-1, HOURS)
        profiles = np.zeros(len(points), np.int64) if profiles is None else np.asarray(profiles, np.int64)
        self.points = np.concatenate([self.points, points])
        self.demand = np.concatenate([self.demand, np.asarray(demand_wh, np.float64).reshape(-1, HOURS)])
        self.profiles = np.concatenate([self.profiles, profiles.reshape(-1)])
        if not (self.due() or (refit and self.fitted)):
            return []
        new: list[ErrorRecord] = []
        if self.fitted:
            new.append(self.score(self.fitted_days, len(self.points)))
            self.errors.append(new[-1])
        self.refit()
        return new

    def score(self, start: int, stop: int) -> ErrorRecord:
        """The current ensemble's error on days [start, stop) (days it must not have been fit on)."""
        if not self.fitted or start < self.fitted_days:
            raise ValueError(f"days from {start} were fit on (the ensemble saw the first {self.fitted_days})")
        p, d = self.points[start:stop], self.demand[start:stop]
        g = self.office.scenario.day_tariffs(self.profiles[start:stop])
        model = prediction_errors(self.ensemble.predict(p), self.office, p, d, g)
        mean = self.demand[: self.fitted_days].mean(axis=0)
        constant = prediction_errors(np.broadcast_to(mean, d.shape), self.office, p, d, g)
        return ErrorRecord(
            fit=self.fits + 1,
            day_from=start,
            day_to=stop,
            fit_days=self.fitted_days,
            mae_wh=model["mae_wh"],
            rmse_wh=model["rmse_wh"],
            usd_per_day_mae=model["usd_per_day_mae"],
            constant_usd_per_day_mae=constant["usd_per_day_mae"],
        )

    def refit(self) -> None:
        """Every member on its bootstrap resample of all the days so far."""
        n = len(self.points)
        previous = self.ensemble.members if (self.ensemble is not None and self.config.warm_start) else None
        members = [
            fit_member(self.config.member, self.points, self.demand, [self.fits + 1, k], previous and previous[k])
            for k in range(self.config.members)
        ]
        self.ensemble = PlanningEnsemble(members)  # the states are taken from these when asked for
        self.fits += 1
        self.fitted_days = n

    # -- state ---------------------------------------------------------------------------------
    def get_state(self) -> dict[str, Any]:
        return {
            "points": self.points.copy(),
            "demand": self.demand.copy(),
            "profiles": self.profiles.copy(),
            "fits": self.fits,
            "fitted_days": self.fitted_days,
            "errors": [e.model_dump() for e in self.errors],
            "ensemble": self.member_states(),
        }

    def set_state(self, state: dict[str, Any]) -> None:
        self.points, self.demand = np.asarray(state["points"]), np.asarray(state["demand"])
        # A state saved before profiles were kept is of a fixed-tariff office: all profile 0.
        self.profiles = np.asarray(state.get("profiles", np.zeros(len(self.points))), np.int64)
        self.fits, self.fitted_days = int(state["fits"]), int(state["fitted_days"])
        self.errors = [ErrorRecord.model_validate(e) for e in state["errors"]]
        # Weights as numpy arrays (a state saved when they were torch tensors is converted: it
        # was unpickled with torch, which its tensors import).
        members = state["ensemble"]
        self.ensemble = None
        if members is not None:
            self._states = [{**m, "weights": {k: np.asarray(v) for k, v in m["weights"].items()}} for m in members]

    def save(self, folder: str | Path) -> Path:
        """member_K/ (each a saved PlanningModel), metadata.json (the config, the fit count, the
        days fit on) and errors.json (the tracked-error records)."""
        from rllib_office.planning.model import METADATA_FILE

        folder = Path(folder)
        folder.mkdir(parents=True, exist_ok=True)
        if self.fitted:
            for k, m in enumerate(self.ensemble.members):
                m.save(folder / f"member_{k}")
        meta = {
            "config": self.config.model_dump(mode="json"),
            "fits": self.fits,
            "fitted_days": self.fitted_days,
            "tracked_usd_per_day_mae": self.tracked_error,
        }
        (folder / METADATA_FILE).write_text(json.dumps(meta, indent=2))
        (folder / ERRORS_FILE).write_text(json.dumps([e.model_dump() for e in self.errors], indent=2))
        return folder


def fit_member(
    config: PlanningModelConfig,
    points: np.ndarray,
    demand: np.ndarray,
    stream: list[int],
    start: PlanningModel | None = None,
) -> PlanningModel:
    """One member on a bootstrap resample of the n days, early-stopped on its out-of-bag days
    (all n when a resample happens to draw every day); `start`: weights to continue from."""
    import torch  # a fit is torch's work (the module imports it only here and for models)

    from rllib_office.planning.fit import _train
    from rllib_office.planning.model import PlanningModel

    n = len(points)
    rng = np.random.default_rng([config.seed, _ENSEMBLE_STREAM, *stream])
    bag = rng.integers(0, n, size=n)
    out = np.setdiff1d(np.arange(n), bag)
    if not len(out):
        out = np.arange(n)
    # The member's config says what it was fit on (heldout_days below data_days, as validated).
    member_config = config.model_copy(update={"data_days": n, "heldout_days": min(len(out), n - 1)})
    threads = torch.get_num_threads()
    with torch.random.fork_rng():
        torch.manual_seed(int(rng.integers(2**31)))
        torch.set_num_threads(config.torch_threads)
        try:
            model = PlanningModel(member_config)
            if start is not None:
                model.load_state_dict(copy.deepcopy(start.state_dict()))
            model.set_statistics(points[bag], demand[bag])
            arrays = (points[bag], demand[bag], points[out], demand[out])
            tensors = [torch.as_tensor(a, dtype=torch.float32) for a in arrays]
            best_epoch, epochs, best_loss = _train(model, member_config, *tensors)
        finally:
            torch.set_num_threads(threads)
    model.eval()
    model.report = {"fit_days": n, "out_of_bag_days": len(out), "best_epoch": best_epoch, "epochs_run": epochs}
    return model
