"""The planning environment (`rllib_office/OfficePlanning-v0`): the office, with the workers
replaced by the planning model."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from rllib_office.planning import PLANNING_ENV_ID
from rllib_office.planning.model import PlanningModel, load_planning_model
from rllib_office.sim.env import OfficeEnv
from rllib_office.sim.office import DayOutcome
from rllib_office.sim.scenario import Scenario

__all__ = ["PLANNING_ENV_ID", "PlanningEnv"]


class PlanningEnv(OfficeEnv):
    """The target office as the planning model predicts it: same spaces, same reward function.

    ## Description
    `OfficeEnv` (its docstring holds the spaces, tables and episode rules) whose day outcome is
    `Office.outcome(points, model.predict(points))`: the spec's money, carbon and reward
    functions applied to the predicted hourly energy of the mean worker, instead of the
    simulated workers' response. What a planning day costs is the model's belief, not data.

    ## Action Space / Observation Space / Rewards / Episode End
    Those of `OfficeEnv` on the model's scenario (the target office it was fit on).

    ## Info
    As `OfficeEnv`; `demand_wh` and every figure derived from it are the model's prediction.

    ## Arguments
    `model`: a `PlanningModel` or a folder it was saved to (`PlanningModel.save`), or a
    `PlanningEnsemble` (its members' mean demand);
    `scenario`: default the model's own (with its overrides); keyword overrides of any field.

    ## Version History
    - v0: first version; `model` may be a `PlanningEnsemble` (no new id: same spaces, same rules).
    """

    def __init__(self, model: str | Path | PlanningModel, scenario: str | Scenario | None = None, **overrides: Any):
        # A model, or anything that predicts like one (planning.ensemble.PlanningEnsemble).
        self.model = load_planning_model(model) if isinstance(model, (str, Path)) else model
        if scenario is None:
            scenario, overrides = self.model.config.scenario, {**self.model.config.scenario_overrides, **overrides}
        super().__init__(scenario, **overrides)

    def _day_outcome(self, points: np.ndarray) -> DayOutcome:
        # The day's tariff as the office would bill it (a real-time-price office's drawn profile).
        out = self.office.outcome(points, self.model.predict(points), self.day_tariff())
        # Each hour is clipped to the training days' range, but an hour may be negative there
        # (curtail_shift_2021's fixed fraction is -0.1, as published), so a day's bill is not
        # bounded below by construction. Never seen (the lowest of 40k extreme days: $68.7);
        # if it happens the log reward is undefined: stop rather than train SAC on NaN.
        if not np.all(out.cost_usd > 0):
            raise ValueError(
                f"planning model predicts a bill of ${out.cost_usd.min():.2f} <= 0 for points "
                f"{np.round(points[np.argmin(out.cost_usd)], 3).tolist()}: its reward is undefined; "
                "refit the model with more data days or use neg_cost as the reward"
            )
        return out
