"""The experiment config: one validated description of a training run, read before Ray starts.

Fields map one to one onto RLlib's SAC config (`rllib_office.orchestration.training.algo_config.algorithm_config`);
a typo, a negative batch size or a planning model config that does not load fails here, in one
line. The schema checks values only: the run folders and datasets an experiment names are looked
up, once, by `rllib_office.orchestration.training.resolve` (a missing one fails there, also in one line).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Annotated, Any, Literal, get_args

from pydantic import Field, field_validator, model_validator

from rllib_office.blackbox.options import (
    BlackBoxKind,
    BlackBoxRun,
    BlackBoxSchedule,
    CmaEsOptions,
    GPOptions,
    TPEOptions,
)
from rllib_office.config_files import ConfigModel, config_path, deep_merge, read_config
from rllib_office.control.schedule import DayRunSchedule
from rllib_office.errors import ConfigError, validated
from rllib_office.orchestration.config.faults import DEFAULT_MAX_FAILURES, MaxFailures
from rllib_office.paths import EXPERIMENT_DIR
from rllib_office.planning.bo_options import CompositeBOOptions
from rllib_office.planning.mpc_options import ModelPredictiveOptions
from rllib_office.rl.screened_policy_options import ScreenedPolicyOptions
from rllib_office.sim.scenario import OfficeChoice
from rllib_office.storage import absolute

if TYPE_CHECKING:
    from rllib_office.planning.config import PlanningModelConfig
    from rllib_office.planning.ensemble import EnsembleConfig

# The kinds of experiment, and the parts each needs (and takes: any other part is an error).
NEEDS: dict[str, tuple[str, ...]] = {
    "online_sac": ("online",),
    "pretrain_sac": ("pretrain",),
    "offline_online_sac": ("online", "init_from"),
    "dagger_sac": ("online", "planning"),
    "offline_dagger_sac": ("online", "planning", "init_from"),
    "two_stage_dagger_sac": ("online", "planning"),
    "cmaes": ("blackbox", "cmaes"),
    "tpe": ("blackbox", "tpe"),
    "gp": ("blackbox", "gp"),
    "random_search": ("blackbox",),
    "reverse_dagger_sac": ("online", "ensemble"),
    "offline_reverse_dagger_sac": ("online", "ensemble", "init_from"),
    "model_predictive": ("model_predictive",),
    "composite_bo": ("composite_bo",),
    "screened_policy": ("screened_policy", "init_from"),
}
Kind = Literal[tuple(NEEDS)]  # NEEDS' keys, spelled once
# The black-box controllers (rllib_office.blackbox): an Optuna sampler deploys one candidate a day.
BLACKBOX_KINDS: tuple[str, ...] = get_args(BlackBoxKind)
# The day-policy kinds without a `sac` section: the black-box searches, model-predictive control,
# composite BO, and a trained policy deployed through the screen (its networks are its run's).
NO_SAC_KINDS: tuple[str, ...] = (*BLACKBOX_KINDS, "model_predictive", "composite_bo", "screened_policy")
# The kinds that plan, or screen, against the day's tariff, which the observation must show.
PLANNING_KINDS: tuple[str, ...] = ("model_predictive", "composite_bo", "screened_policy")
# The kinds whose `algorithm` may be other than SAC (rllib_office.rl.algorithm_registry): the
# DAgger and Reverse DAgger mixes are SAC's only.
ALGORITHM_KINDS: tuple[str, ...] = ("online_sac", "pretrain_sac", "offline_online_sac")
# Where each DAgger kind's planning model gets its data (rllib_office.rl.mixing): random days
# first (billed as TOU), or the run's own first real days (2-Stage).
PLANNING_DATA = {"dagger_sac": "random", "offline_dagger_sac": "random", "two_stage_dagger_sac": "own"}


Beta = Annotated[float, Field(ge=0, lt=1)]  # an Adam beta: 1 or more never forgets, below 0 diverges


class SACParams(ConfigModel):
    """The paper's SAC (docs/method.md, "The protocol"); RLlib defaults where it is silent."""

    hidden: list[Annotated[int, Field(ge=1)]] = Field(min_length=1)
    activation: Literal["tanh", "relu", "elu", "silu"]
    actor_lr: float = Field(gt=0, allow_inf_nan=False)
    critic_lr: float = Field(gt=0, allow_inf_nan=False)
    alpha_lr: float = Field(gt=0, allow_inf_nan=False)
    adam_betas: tuple[Beta, Beta]
    gamma: float = Field(ge=0, le=1)
    tau: float = Field(gt=0, le=1)
    initial_alpha: float = Field(gt=0, allow_inf_nan=False)
    twin_q: bool
    batch_size: int = Field(ge=1)
    target_entropy: float | Literal["auto"] = Field(
        description="SAC's entropy target; auto: RLlib's -|A| (-10); lower: a less random deployed action"
    )


class CQLParams(ConfigModel):
    """RLlib's CQL (and Cal-QL) regularizer, as its CQLConfig names the fields."""

    min_q_weight: float = Field(ge=0, allow_inf_nan=False, description="the conservative term's weight (0: SAC)")
    bc_iters: int = Field(ge=0, description="minibatches of behaviour cloning before the actor follows the critics")
    temperature: float = Field(gt=0, allow_inf_nan=False, description="temperature of the regularizer's logsumexp")
    num_actions: int = Field(ge=1, description="actions sampled per state for the regularizer (random and policy)")
    deterministic_backup: bool = Field(description="Bellman target without the entropy term")


class IQLParams(ConfigModel):
    """RLlib's IQL, as its IQLConfig names the fields."""

    beta: float = Field(gt=0, allow_inf_nan=False, description="inverse temperature of the advantage-weighted actor")
    expectile: float = Field(gt=0, lt=1, description="expectile of the value function's regression")
    value_lr: float = Field(gt=0, allow_inf_nan=False, description="the value function's learning rate")


class TQCParams(ConfigModel):
    """RLlib's TQC (truncated quantile critics), as its TQCConfig names the fields."""

    n_quantiles: int = Field(ge=1, description="quantiles per critic")
    n_critics: int = Field(ge=1, description="quantile critics")
    top_quantiles_to_drop_per_net: int = Field(ge=0, description="top quantiles per critic cut from the target")


class MARWILParams(ConfigModel):
    """RLlib's MARWIL, as its MARWILConfig names the fields."""

    beta: float = Field(ge=0, le=1, description="advantage weighting (0: behaviour cloning)")
    vf_coeff: float = Field(ge=0, allow_inf_nan=False, description="weight of the value function's loss")
    bc_logstd_coeff: float = Field(ge=0, allow_inf_nan=False, description="bonus on the policy's log std")


class BCParams(ConfigModel):
    """RLlib's BC (MARWIL with beta 0), as its BCConfig names the fields."""

    bc_logstd_coeff: float = Field(ge=0, allow_inf_nan=False, description="bonus on the policy's log std")


class OnlineSchedule(ConfigModel):
    """How real days are deployed and learned from."""

    real_days: int = Field(ge=1, description="stop after this many real (target) days")
    days_per_iteration: int = Field(ge=1, description="days deployed with one policy before it learns")
    updates_per_day: float = Field(ge=0, allow_inf_nan=False)
    learning_starts_days: int = Field(ge=0)
    actor_starts_days: int = Field(
        ge=0, description="critic warm-up: the actor's first update waits for this many real days (0: none)"
    )
    replay_capacity: int = Field(ge=1)
    eval_every_days: int = Field(ge=1)
    eval_days: int = Field(ge=1)
    checkpoint_every_iterations: int = Field(ge=1)
    explore_every_iterations: int = Field(
        ge=1, description="deploy the stochastic policy every k-th iteration, the deterministic one otherwise"
    )
    checkpoints_to_keep: int = Field(ge=1, description="the latest checkpoints a run keeps (resuming needs one)")
    offline_fraction: float = Field(
        ge=0, lt=1,
        description="share of each update's batch from the pretraining's dataset (needs init_from; 0: real days only)",
    )  # fmt: skip


class PretrainSchedule(ConfigModel):
    """Offline SAC on a dataset of simulated days."""

    dataset: str = Field(description="a shipped dataset config's name (offline_data/NAME) or a folder (data.locate)")
    epochs: float = Field(gt=0, allow_inf_nan=False)
    updates_per_iteration: int = Field(ge=1)
    checkpoint_every_epochs: float = Field(gt=0, allow_inf_nan=False)

    @field_validator("dataset")
    @classmethod
    def _named_or_folder(cls, value: str) -> str:
        """A shipped dataset's name stays a name; anything else a folder made absolute (storage.absolute)."""
        from rllib_office.data.locate import dataset_name

        return value if dataset_name(value) is not None else absolute(value)

    def iterations(self, batch_size: int, dataset_rows: int) -> int:
        """Training iterations of `epochs` over a dataset of `dataset_rows` transitions."""
        return max(1, math.ceil(self.epochs * dataset_rows / (self.updates_per_iteration * batch_size)))


class PlanningSchedule(ConfigModel):
    """DAgger's planning model and its blending schedule (Alg. 1: M_1, beta)."""

    model: str = Field(description="planning model config: a name in tune_configs/planning/ or a YAML path")
    model_overrides: dict[str, Any] = Field(default_factory=dict, description="fields of that config to override")
    initial_ratio: float = Field(
        ge=0, allow_inf_nan=False, description="M_1: planning days per real day in the first blending iteration"
    )
    decay: float = Field(gt=0, le=1, description="beta: M_{i+1} = beta M_i")


class EnsembleSchedule(ConfigModel):
    """Reverse DAgger: the online planning ensemble and its reverse schedule (docs/method.md)."""

    model: str = Field(description="each member's planning model config: a name in tune_configs/planning/ or a path")
    model_overrides: dict[str, Any] = Field(default_factory=dict, description="fields of that config to override")
    members: int = Field(ge=1, description="K: bootstrapped members, each fit on its own resample of the real days")
    first_fit_days: int = Field(ge=2, description="real days before the first fit (a multiple of days_per_iteration)")
    refit_every_days: int = Field(
        ge=1, description="N: refit on all real days so far every N more (a multiple of days_per_iteration)"
    )
    warm_start: bool = Field(description="a refit continues from each member's last weights (else a fresh init)")
    max_ratio: float = Field(
        ge=0, allow_inf_nan=False, description="planning days per real day at a tracked error of error_low_usd or less"
    )
    error_high_usd: float = Field(
        gt=0, allow_inf_nan=False, description="tracked error ($/day MAE) at or above which no planning days are added"
    )
    error_low_usd: float = Field(
        ge=0, allow_inf_nan=False, description="tracked error ($/day MAE) at or below which max_ratio is reached"
    )
    max_disagreement_usd: float | None = Field(
        gt=0, allow_inf_nan=False,
        description="drop planning days whose bill the members' sd exceeds ($); null keeps them all",
    )  # fmt: skip
    screen_candidates: int | None = Field(
        ge=1, description="exploratory candidates drawn per real day and screened by the ensemble; null: no screening"
    )
    screen_kappa: float = Field(
        ge=0, allow_inf_nan=False, description="a candidate passes if mean + kappa sd of its bill minus TOU's is <= 0"
    )

    @model_validator(mode="after")
    def _ramp(self) -> EnsembleSchedule:
        if self.error_low_usd >= self.error_high_usd:
            low, high = self.error_low_usd, self.error_high_usd
            raise ValueError(f"error_low_usd ({low}) must be below error_high_usd ({high})")
        return self


class ScoreParams(ConfigModel):
    """How a run's tables become scores (docs/method.md, "The scores")."""

    window_days: int = Field(ge=1, description="trailing window of the data cost and final cost")
    dip_days: int | None = Field(
        None,
        ge=1,
        description="a fine-tuning's dip: its worst trailing window above its first evaluation, in these days",
    )


class Experiment(OfficeChoice):
    """One training run (a Tune experiment of one trial)."""

    name: str
    kind: Kind
    description: str = ""
    seed: int = Field(ge=0, description="RLlib's and numpy's seeds take no negative value")
    num_env_runners: int = Field(ge=0)
    sac: SACParams | None = None  # every SAC kind needs it; the black-box kinds take none
    algorithm: str = Field(
        default="sac",
        description="the RLlib algorithm of a SAC-protocol kind: sac, cql, cal_ql, tqc, iql, marwil, bc, or a "
        "registered one (docs/offline_algorithms.md)",
    )
    cql: CQLParams | None = None  # algorithm cql and cal_ql only
    iql: IQLParams | None = None  # algorithm iql only
    tqc: TQCParams | None = None  # algorithm tqc only
    marwil: MARWILParams | None = None  # algorithm marwil only
    bc: BCParams | None = None  # algorithm bc only
    algorithm_options: dict[str, Any] = Field(
        default_factory=dict, description="a registered algorithm's options (its own model checks them)"
    )
    online: OnlineSchedule | None = None
    pretrain: PretrainSchedule | None = None
    init_from: str | None = Field(
        None, description="a shipped pretraining's name (rllib_office/pretrained/NAME), a run folder or a checkpoint"
    )
    planning: PlanningSchedule | None = None
    ensemble: EnsembleSchedule | None = None
    blackbox: BlackBoxSchedule | None = None
    cmaes: CmaEsOptions | None = None
    tpe: TPEOptions | None = None
    gp: GPOptions | None = None
    model_predictive: ModelPredictiveOptions | None = None
    composite_bo: CompositeBOOptions | None = None
    screened_policy: ScreenedPolicyOptions | None = None
    score: ScoreParams
    max_failures: MaxFailures = DEFAULT_MAX_FAILURES  # `train`'s fault policy (a sweep's is the sweep's)

    @field_validator("init_from")
    @classmethod
    def _shipped_or_folder(cls, value: str | None) -> str | None:
        """A shipped pretraining's name becomes its bundle's folder; anything else a folder made
        absolute where the command runs (storage.absolute; a URI as it is): Tune runs each trial in
        a working folder of its own, where the shipped configs' relative `results/pretrain_sac`
        would name nothing; and a fine-tuning's balanced replay reads its pretraining's dataset
        folder from that run's experiment.json, wherever the fine-tuning runs."""
        from rllib_office.pretrained import shipped_pretraining

        if value is None:
            return None
        shipped = shipped_pretraining(value)
        return str(shipped) if shipped is not None else absolute(value)

    @model_validator(mode="before")
    @classmethod
    def _sections_of_the_algorithm(cls, data: Any) -> Any:
        """Another algorithm's options are refused by name, before their own fields are checked."""
        from rllib_office.rl.algorithm_registry import SECTIONS, traits

        if not isinstance(data, dict):
            return data
        name = data.get("algorithm", "sac")
        try:
            own = traits(name).section if isinstance(name, str) else None
        except ValueError:
            return data  # an unknown name: `_algorithm_parts` says which there are
        for section in SECTIONS:
            given = data.get(section)
            if given is not None and section != own:
                field = f"{section}.{next(iter(given))}" if isinstance(given, dict) and given else section
                takes = f"its options are `{own}`" if own else "it takes none of these sections"
                raise ValueError(f"`{field}`: algorithm {name!r} takes no `{section}` options ({takes})")
        return data

    @model_validator(mode="after")
    def _parts_match_kind(self) -> Experiment:
        needs = NEEDS[self.kind]
        if (self.sac is None) != (self.kind in NO_SAC_KINDS):
            raise ValueError(f"kind {self.kind!r} " + ("takes no `sac`" if self.sac else "needs `sac`"))
        parts = ("online", "pretrain", "init_from", "planning", "ensemble", "blackbox", *PLANNING_KINDS)
        for part in (*parts, *BLACKBOX_KINDS[:-1]):
            present = getattr(self, part) is not None
            if part in needs and not present:
                raise ValueError(f"kind {self.kind!r} needs `{part}`")
            if part not in needs and present:
                raise ValueError(f"kind {self.kind!r} takes no `{part}`")
        self._algorithm_parts()
        if self.online is not None and self.online.real_days % self.online.days_per_iteration:
            raise ValueError(
                f"online.real_days ({self.online.real_days}) must be a multiple of "
                f"online.days_per_iteration ({self.online.days_per_iteration})"
            )
        if self.online is not None and self.online.offline_fraction > 0 and "init_from" not in needs:
            raise ValueError(
                f"online.offline_fraction ({self.online.offline_fraction}): kind {self.kind!r} has no pretraining "
                "whose dataset it could replay; it takes 0 (kinds with init_from take more)"
            )
        for part in ("blackbox", *PLANNING_KINDS):
            b = getattr(self, part)
            if b is not None and b.real_days % b.days_per_iteration:
                raise ValueError(
                    f"{part}.real_days ({b.real_days}) must be a multiple of "
                    f"{part}.days_per_iteration ({b.days_per_iteration})"
                )
        office = self.office if self.kind in PLANNING_KINDS else None
        if office is not None and office.tariffs is not None and "price" not in office.observation:
            raise ValueError(
                f"kind {self.kind!r} plans against the day's tariff, which {self.scenario!r}'s observation "
                f"({list(office.observation)}) does not show: add `price` to its observation"
            )
        b = self.blackbox
        if b is not None and b.context == "observation":
            office = self.office
            if office.tariffs is None or office.observation != ("price",):
                raise ValueError(
                    f"blackbox.context 'observation' needs an office whose observation is a catalogue's price "
                    f"profile (scenario officelearn-2021-rtp); {self.scenario!r} shows "
                    + ("one fixed tariff" if office.tariffs is None else f"{list(office.observation)}")
                    + ": use context 'none'"
                )
        return self

    def _algorithm_parts(self) -> None:
        """`algorithm` names a known algorithm on a kind it runs on, with its own section alone."""
        from rllib_office.rl.algorithm_registry import SECTIONS, check_options, traits

        if self.algorithm != "sac" and self.kind not in ALGORITHM_KINDS:
            raise ValueError(
                f"algorithm {self.algorithm!r}: kind {self.kind!r} runs SAC only; "
                f"other algorithms run on {', '.join(ALGORITHM_KINDS)}"
            )
        t = traits(self.algorithm)
        if t.offline_only and self.kind != "pretrain_sac":
            raise ValueError(f"algorithm {self.algorithm!r} learns from a dataset only: kind must be 'pretrain_sac'")
        for section in SECTIONS:
            present = getattr(self, section) is not None
            if section == t.section and not present:
                raise ValueError(f"algorithm {self.algorithm!r} needs `{section}`")
            if section != t.section and present:  # (refused before this by `_sections_of_the_algorithm`)
                raise ValueError(f"algorithm {self.algorithm!r} takes no `{section}` options")
        check_options(self.algorithm, self.algorithm_options)

    @property
    def day_run(self) -> OnlineSchedule | DayRunSchedule | None:
        """The section that counts the run's real days (`real_days`, `checkpoint_every_iterations`):
        the online schedule or the day-by-day kind's own; None for a pretraining."""
        return self.online or self.blackbox or self.model_predictive or self.composite_bo or self.screened_policy

    def blackbox_run(self) -> BlackBoxRun:
        """What a black-box controller needs of this experiment (rllib_office.blackbox)."""
        fields = {"kind", "seed", "scenario", "scenario_overrides", "blackbox", "cmaes", "tpe", "gp"}
        return BlackBoxRun.model_validate(self.model_dump(include=fields))

    def _fit_on(self, model: str, overrides: dict[str, Any]) -> PlanningModelConfig:
        """A planning model's validated config (a name in tune_configs/planning/ or a path), fit on
        this experiment's office with its seed, then `overrides`."""
        from rllib_office.planning.config import load_planning_config

        target = {"scenario": self.scenario, "scenario_overrides": self.scenario_overrides, "seed": self.seed}
        return load_planning_config(model, {**target, **overrides})

    def planning_model_config(self) -> PlanningModelConfig:
        """The planning model's validated config, fit on this experiment's office with its seed."""
        return self._fit_on(self.planning.model, self.planning.model_overrides)

    def ensemble_config(self) -> EnsembleConfig:
        """The online ensemble's validated config: members fit on this experiment's office and seed."""
        from rllib_office.planning.ensemble import EnsembleConfig

        e = self.ensemble
        member = self._fit_on(e.model, e.model_overrides)
        fields = {"members": e.members, "first_fit_days": e.first_fit_days, "refit_every_days": e.refit_every_days}
        return EnsembleConfig(member=member, warm_start=e.warm_start, **fields)

    def model_predictive_ensemble(self) -> EnsembleConfig:
        """The model-predictive controller's online ensemble: members fit on this office and seed."""
        return self._online_ensemble(self.model_predictive)

    def screened_policy_ensemble(self) -> EnsembleConfig:
        """The screened policy's online ensemble (its screen's members): fit on this office and seed."""
        return self._online_ensemble(self.screened_policy)

    def _online_ensemble(self, m: ModelPredictiveOptions | ScreenedPolicyOptions) -> EnsembleConfig:
        from rllib_office.planning.ensemble import EnsembleConfig

        member = self._fit_on(m.model, m.model_overrides)
        fields = {"members": m.members, "first_fit_days": m.first_fit_days, "refit_every_days": m.refit_every_days}
        return EnsembleConfig(member=member, warm_start=m.warm_start, **fields)

    def _check_ensemble(self) -> None:
        """The members' config loads, and the fits fall on iteration boundaries."""
        if self.model_predictive is not None:
            self.model_predictive_ensemble()
        if self.screened_policy is not None:
            self.screened_policy_ensemble()
        if self.ensemble is None:
            return
        self.ensemble_config()
        per = self.online.days_per_iteration
        for field in ("first_fit_days", "refit_every_days"):
            days = getattr(self.ensemble, field)
            if days % per:
                raise ConfigError(
                    f"experiment {self.name!r}: ensemble.{field}: {days} must be a multiple of "
                    f"online.days_per_iteration ({per})"
                )

    def _check_planning(self) -> None:
        """The planning model's config loads, and its data days fit the run's schedule."""
        if self.planning is not None and self.office.tariffs is not None:
            raise ConfigError(
                f"experiment {self.name!r}: planning: DAgger's data days are billed at one fixed TOU tariff, and "
                f"scenario {self.scenario!r} draws each day's tariff (real-time prices); use a Reverse DAgger "
                "kind (its ensemble bills each day's tariff) or a kind without `planning` there"
            )
        self._check_ensemble()
        if self.planning is None:
            return
        days = self.planning_model_config().data_days
        o = self.online
        where = f"experiment {self.name!r}: planning.model_overrides.data_days"
        if days % o.days_per_iteration:
            per = o.days_per_iteration
            raise ConfigError(f"{where}: {days} must be a multiple of online.days_per_iteration ({per})")
        if days >= o.real_days:
            raise ConfigError(f"{where}: {days} must be below online.real_days ({o.real_days}), or nothing is blended")


def load_experiment(path: str | Path, overrides: dict[str, Any] | None = None) -> Experiment:
    """A validated Experiment from a shipped name (`online_sac`) or a YAML file (with `extends:`)
    and `--set` overrides; the run folders and datasets it names are looked up later, by
    `rllib_office.orchestration.training.resolve`."""
    data = read_config(config_path(path, EXPERIMENT_DIR, "experiment", noun="experiment"))
    if overrides:
        data = deep_merge(data, overrides)
    source = f"experiment {data.get('name', Path(path).stem)!r}"
    exp = validated(Experiment, data, source)
    _ = exp.office  # the scenario must load too (and is kept: the run uses this one)
    exp._check_planning()
    return exp
