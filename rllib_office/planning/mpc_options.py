"""The model-predictive controller's options (`model_predictive:` of its experiment), validated
once at the edge (the experiment config) and handed down: pydantic only (no torch), so the
experiment schema imports it before anything heavy loads."""

from __future__ import annotations

from typing import Any, Literal, get_args

from pydantic import Field, field_validator

from rllib_office.config_files import ConfigModel
from rllib_office.control.schedule import DayRunSchedule

# How a day's plan explores (docs/method.md, "Model-predictive control"):
# thompson: one member drawn per day (seeded), the plan minimizes that member's predicted bill;
# optimism: the members' mean bill minus optimism_beta times their sd (optimism under uncertainty);
# mean: the members' mean bill (greedy: no exploration beyond the ensemble's own disagreement).
Exploration = Literal["thompson", "optimism", "mean"]

# A probe's plan (ProbeOptions.plan): the steps it tries in order, the first that gives a plan
# passing its gate and the screen is deployed (ModelPredictivePolicy.probe; docs/method.md).
ProbePlan = Literal[
    "thompson", "least_seen_hour", "thompson_else_least_seen_hour", "unseen_swap_else_thompson", "unseen_swap"
]
PROBE_STEPS: dict[str, tuple[str, ...]] = {
    "thompson": ("thompson",),
    "least_seen_hour": ("least_seen_hour",),
    "thompson_else_least_seen_hour": ("thompson", "least_seen_hour"),
    "unseen_swap_else_thompson": ("unseen_swap", "thompson"),
    "unseen_swap": ("unseen_swap",),
}
assert set(PROBE_STEPS) == set(get_args(ProbePlan)), "each probe plan names its steps"


class ProbeOptions(ConfigModel):
    """Conservative probes (docs/method.md, "With rank members and probes"): on some days, a plan
    beyond the trust radius (`plan`: one Thompson-drawn member's over the whole box, deployed only
    where that member bills it below the anchor; the anchor with its least-varied hour redrawn; or
    the anchor with two hours swapped into an order of the points no real day has shown),
    deployed only where it passes the screen against TOU's points and the trailing window's bill
    would stay below TOU's even if the probe billed the worst day the office has billed."""

    every_days: int = Field(ge=1, description="at most one probe day in this many real days")
    window_days: int = Field(
        ge=1, description="the budget's trailing window (days): the score's window keeps the data cost at 0"
    )
    margin_usd: float = Field(
        ge=0, allow_inf_nan=False,
        description="$/day the window's mean, with the probe billed at the worst day so far, must stay below "
        "the members' lowest estimate of TOU's bill of those days",
    )  # fmt: skip
    gain_usd: float = Field(
        allow_inf_nan=False,
        description="$ the drawn member's bill of the probe must be below the anchor's billed cost (negative: a "
        "probe it bills up to that much above the anchor's)",
    )  # fmt: skip
    sigma0: float = Field(
        gt=0, le=2, allow_inf_nan=False,
        description="CMA-ES's initial step of a probe's plan (action units), over the whole box",
    )  # fmt: skip
    plan: ProbePlan = Field(
        default="thompson",
        description="a probe's plan: thompson (a member's whole-box plan, gated on its gain), least_seen_hour "
        "(the anchor with its least-varied hour's action drawn at random; no gain gate), "
        "thompson_else_least_seen_hour (thompson's plan where it passes its gate and the screen, else "
        "least_seen_hour's), unseen_swap (the anchor with two hours' points swapped into an order no real day "
        "showed, the one the lowest member bills least first, where it passes the screen; none once every swap "
        "of the anchor has been shown), or unseen_swap_else_thompson (unseen_swap's, else thompson's plan); the "
        "default is the plan of runs kept before the field",
    )
    redraw_after_days: int | None = Field(
        default=None, ge=1,
        description="least_seen_hour and thompson_else_least_seen_hour: the least-seen hour is redrawn only once "
        "this many days have passed since the last probe (with thompson_else_least_seen_hour, thompson's plan is "
        "tried on every due day; a failed one keeps the day free); null: on any due day (where thompson's fails)",
    )  # fmt: skip
    start: Literal["anchor", "random"] = Field(
        description="CMA-ES's mean for a probe's plan: the anchor, or a uniform draw in the box (seeded per day)"
    )
    backoff: float = Field(
        ge=1, le=10, allow_inf_nan=False,
        description="every_days times this for each probe since a bill last beat the anchor's (1: a fixed interval)",
    )  # fmt: skip


class ModelPredictiveOptions(DayRunSchedule):
    """Its day schedule (DayRunSchedule's), its online ensemble, its planner (cmaes.CMA) and its screen."""

    model: str = Field(description="each member's planning model config: a name in tune_configs/planning/ or a path")
    model_overrides: dict[str, Any] = Field(default_factory=dict, description="fields of that config to override")
    members: int = Field(ge=1, description="K: bootstrapped members, each fit on its own resample of the real days")
    first_fit_days: int = Field(ge=2, description="real days before the first fit (TOU, perturbed, until then)")
    refit_every_days: int = Field(ge=1, description="refit on all real days so far every N more")
    warm_start: bool = Field(description="a refit continues from each member's last weights (else a fresh init)")
    first_days_sigma: float = Field(
        ge=0, le=2, allow_inf_nan=False,
        description="before the first fit: TOU's action of the day plus N(0, sigma^2) per hour (seeded), clipped",
    )  # fmt: skip
    exploration: Exploration = Field(description="thompson | optimism | mean (the module comment above)")
    optimism_beta: float = Field(ge=0, allow_inf_nan=False, description="optimism: members' sd of the bill subtracted")
    kappa: float = Field(
        ge=0, allow_inf_nan=False,
        description="the screen: a plan is deployed if mean + kappa sd over members of its bill minus TOU's is <= 0",
    )  # fmt: skip
    cma_generations: int = Field(ge=1, description="CMA-ES generations per plan (fixed budget)")
    cma_popsize: int = Field(ge=2, description="CMA-ES candidates per generation")
    cma_sigma0: float = Field(gt=0, le=2, allow_inf_nan=False, description="CMA-ES initial step size (action units)")
    trust_radius: float | None = Field(
        gt=0, le=2, allow_inf_nan=False,
        description="a plan moves at most this far from CMA-ES's mean in each hour (action units); null: the whole box",
    )  # fmt: skip
    plan_from: Literal["yesterday", "best_seen", "best_billed", "tou"] = Field(
        description="CMA-ES's mean: the last action deployed on a day of the same tariff (TOU's on its first), "
        "the best of the run's deployed days by the members' mean bill under the day's tariff, the anchor "
        "(the deployed day of the same tariff with the least bill, else the prior's action, else TOU's), "
        "or TOU's action"
    )
    trust_growth: float = Field(
        ge=1, le=10, allow_inf_nan=False,
        description="the trust radius times this for every trust_patience_days days of a tariff whose bill did "
        "not beat the anchor's (capped at the whole box); back to trust_radius when one does; 1: fixed",
    )  # fmt: skip
    trust_patience_days: int = Field(
        ge=1, description="days of a tariff without a cheaper bill before the trust radius grows"
    )
    prior: str | None = Field(
        description="a pretrained SAC bundle (a shipped name in rllib_office/pretrained/, or a bundle folder): its "
        "deterministic action of each tariff is the first day's plan, the first days' centre and the fallback "
        "in place of TOU's points; null: TOU's action",
    )
    screen_anchor: bool = Field(
        description="also screen a plan against the anchor's points (the least-billed deployed day of the tariff): "
        "deployed only if the members' bound of its bill minus the anchor's is <= 0 too",
    )

    probe: ProbeOptions | None = Field(
        description="conservative probes beyond the trust radius (ProbeOptions); null: none"
    )
    refit_on_surprise_usd: float | None = Field(
        default=None, gt=0, allow_inf_nan=False,
        description="refit the ensemble at once, not waiting for refit_every_days, when a day's bill exceeds the "
        "members' mean prediction of it by more than this ($/day): a plan the members misjudged is not repeated "
        "until the next scheduled fit; null: on schedule only (the default of runs kept before the field)",
    )  # fmt: skip

    @field_validator("prior")
    @classmethod
    def _a_bundle(cls, value: str | None) -> str | None:
        """A shipped bundle's name becomes its folder; a folder must hold a bundle (bundle.json)."""
        from pathlib import Path

        from rllib_office.pretrained import shipped_names, shipped_pretraining
        from rllib_office.pretrained.bundle import is_bundle

        if value is None:
            return None
        shipped = shipped_pretraining(value)
        if shipped is not None:
            return str(shipped)
        if not is_bundle(Path(value).expanduser()):
            raise ValueError(f"not a pretrained bundle (shipped: {', '.join(shipped_names())}; or a bundle folder)")
        return str(Path(value).expanduser().resolve())
