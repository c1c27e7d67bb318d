"""The screened policy's options (`screened_policy:` of its experiment; the policy itself is the
experiment's `init_from`), validated once at the edge: pydantic only (no torch, no RLlib), so the
experiment schema imports it before anything heavy loads."""

from __future__ import annotations

from typing import Any

from pydantic import Field

from rllib_office.control.schedule import DayRunSchedule


class ScreenedPolicyOptions(DayRunSchedule):
    """Its day schedule (DayRunSchedule's), the online ensemble its screen asks, and the screen."""

    model: str = Field(description="each member's planning model config: a name in tune_configs/planning/ or a path")
    model_overrides: dict[str, Any] = Field(default_factory=dict, description="fields of that config to override")
    members: int = Field(ge=1, description="K: bootstrapped members, each fit on its own resample of the real days")
    first_fit_days: int = Field(
        ge=2, description="real days before the first fit (until then the policy's action and TOU's on alternate days)"
    )
    refit_every_days: int = Field(ge=1, description="refit on all real days so far every N more")
    warm_start: bool = Field(description="a refit continues from each member's last weights (else a fresh init)")
    kappa: float = Field(
        ge=0, allow_inf_nan=False,
        description="the screen: the policy's action is deployed if mean + kappa sd over members of its bill minus "
        "TOU's is <= 0, else TOU's points",
    )  # fmt: skip
