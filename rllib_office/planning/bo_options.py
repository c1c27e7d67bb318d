"""The composite Bayesian-optimization controller's options (`composite_bo:` of its experiment),
validated once at the edge (the experiment config) and handed down: pydantic only (no torch, no
BoTorch), so the experiment schema imports it before anything heavy loads."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from rllib_office.control.schedule import DayRunSchedule

# The acquisition each day's plan maximizes over the composite objective (docs/method.md,
# "Composite Bayesian optimization"); all are BoTorch's Monte-Carlo acquisitions:
# qucb: qUpperConfidenceBound(beta=ucb_beta) of the negative bill (optimism);
# qlognei: qLogNoisyExpectedImprovement over the days deployed (noisy incumbents);
# qsimple_regret: qSimpleRegret, the posterior mean of the negative bill (greedy).
Acquisition = Literal["qucb", "qlognei", "qsimple_regret"]


class CompositeBOOptions(DayRunSchedule):
    """Its day schedule (DayRunSchedule's), its demand GP, its acquisition and its screen."""

    first_fit_days: int = Field(ge=2, description="real days before the first GP (TOU, perturbed, until then)")
    first_days_sigma: float = Field(
        ge=0, le=2, allow_inf_nan=False,
        description="before the first GP: TOU's action of the day plus N(0, sigma^2) per hour (seeded), clipped",
    )  # fmt: skip
    refit_growth: float = Field(
        gt=1, allow_inf_nan=False,
        description="the GP's hyperparameters are refit (fit_gpytorch_mll) when the days have grown by this factor "
        "since the last fit; between fits the GP conditions on every day with the last hyperparameters",
    )  # fmt: skip
    max_train_days: int = Field(ge=2, description="the GP is conditioned on the newest N days (bounds a plan's time)")
    acquisition: Acquisition = Field(description="qucb | qlognei | qsimple_regret (the module comment above)")
    ucb_beta: float = Field(ge=0, allow_inf_nan=False, description="qucb only: the posterior sd's weight")
    mc_samples: int = Field(ge=1, description="Monte-Carlo samples of the acquisition (SobolQMCNormalSampler)")
    num_restarts: int = Field(ge=1, description="optimize_acqf's L-BFGS-B restarts")
    raw_samples: int = Field(ge=1, description="optimize_acqf's raw samples for choosing the restarts")
    maxiter: int = Field(ge=1, description="optimize_acqf's L-BFGS-B iterations per restart")
    trust_radius: float | None = Field(
        gt=0, le=2, allow_inf_nan=False,
        description="a plan moves at most this far (action units, each hour) from the best day seen by the GP's "
        "mean bill under the day's tariff (TOU's action before); null: the whole box",
    )  # fmt: skip
    members: int = Field(ge=1, description="the screen's members: joint posterior draws of the plan's and TOU's bills")
    kappa: float = Field(
        ge=0, allow_inf_nan=False,
        description="the screen: a plan is deployed if mean + kappa sd over members of its bill minus TOU's is <= 0",
    )  # fmt: skip
    torch_threads: int = Field(ge=1, description="torch threads while fitting and planning (restored after)")

    @model_validator(mode="after")
    def _raw_covers_restarts(self) -> CompositeBOOptions:
        if self.raw_samples < self.num_restarts:
            raise ValueError(f"raw_samples ({self.raw_samples}) must be at least num_restarts ({self.num_restarts})")
        if self.max_train_days < self.first_fit_days:
            raise ValueError(f"max_train_days ({self.max_train_days}) must be at least first_fit_days")
        return self
