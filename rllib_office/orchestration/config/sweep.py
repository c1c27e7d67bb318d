"""The sweep config: which experiments a Ray Tune experiment runs, over which grid, with what.

A sweep YAML (`tune_configs/sweeps/`) names experiment YAMLs and a grid (or samples) over any
experiment field, written as a dotted path (`seed`, `sac.actor_lr`, `online.real_days`). Every
combination is validated here, before Ray starts, by building the Experiment it would run: a
typo in a field, a value out of range or a missing experiment file fails in one line that names
the sweep's field. Trials that need a pretrained checkpoint (their experiment has `init_from`)
get it from the sweep's `pretrain` stage, which is a finished run folder or is trained first.
Values only, as the experiment schema: `run_sweep` looks the run folders and datasets up
(rllib_office.orchestration.training.resolve).
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Iterable, Iterator
from pathlib import Path
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from rllib_office.config_files import ConfigModel, config_path, deep_merge, nested, read_config
from rllib_office.errors import ConfigError, validated
from rllib_office.orchestration.config.experiment import Experiment
from rllib_office.orchestration.config.faults import DEFAULT_MAX_FAILURES, MaxFailures
from rllib_office.paths import EXPERIMENT_DIR, SWEEP_DIR

SEED = "seed"
PRETRAIN_CHECKPOINT = "pretrain_checkpoint"  # the trial parameter naming the checkpoint fine-tuned


class ExperimentRef(ConfigModel):
    """One experiment of the sweep: a YAML in tune_configs/experiments/ (by name) or a path."""

    config: str
    label: str | None = Field(None, description="the name in plots and tables (default: the experiment's name)")
    overrides: dict[str, Any] = Field(default_factory=dict, description="for this experiment, after the sweep's")


class Domain(ConfigModel):
    """A sampled dimension (Tune's search space): exactly one of the four."""

    uniform: tuple[float, float] | None = None
    loguniform: tuple[float, float] | None = None
    randint: tuple[int, int] | None = None
    choice: list[Any] | None = None

    @model_validator(mode="after")
    def _one(self) -> Domain:
        given = [k for k in ("uniform", "loguniform", "randint", "choice") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError("give exactly one of uniform, loguniform, randint, choice")
        bounds = self.uniform or self.loguniform or self.randint
        if bounds is not None and not (math.isfinite(bounds[0]) and math.isfinite(bounds[1]) and bounds[0] < bounds[1]):
            raise ValueError(f"{given[0]}: [low, high] with low < high, both finite (got {list(bounds)})")
        if self.loguniform is not None and self.loguniform[0] <= 0:
            raise ValueError(f"loguniform: low must be > 0 (got {self.loguniform[0]})")
        if self.choice is not None and not self.choice:
            raise ValueError("choice: give at least one value")
        return self

    def representatives(self) -> list[Any]:
        """Values that bound the domain: validating them validates every sample."""
        if self.choice is not None:
            return list(self.choice)
        low, high = self.uniform or self.loguniform or self.randint
        return [low, high - 1] if self.randint else [low, high]

    def tune_domain(self) -> Any:
        from ray import tune

        if self.choice is not None:
            return tune.choice(self.choice)
        if self.uniform is not None:
            return tune.uniform(*self.uniform)
        if self.loguniform is not None:
            return tune.loguniform(*self.loguniform)
        return tune.randint(*self.randint)


class PretrainStage(ConfigModel):
    """The checkpoint(s) that trials with `init_from` fine-tune.

    `run` names a pretrain run folder: used as it is when finished, else `experiment` is trained
    into it first (resuming an interrupted one). Without `run`, it is trained into the sweep's
    folder (`OUT/pretrain`). `checkpoints`: `final`, or N checkpoints evenly spaced along the
    pretraining (the last included), each a dimension of the grid (the ablation).
    """

    experiment: str
    run: str | None = None
    overrides: dict[str, Any] = Field(default_factory=dict)
    checkpoints: Literal["final"] | int = Field(
        "final", description="`final`, or N checkpoints evenly spaced along the pretraining (a grid dimension)"
    )

    @model_validator(mode="after")
    def _positive(self) -> PretrainStage:
        if self.checkpoints != "final" and self.checkpoints < 1:
            raise ValueError("checkpoints: `final` or a number >= 1")
        return self


class Resources(ConfigModel):
    cpu: float = Field(1.0, gt=0, allow_inf_nan=False)
    gpu: float = Field(0.0, ge=0, allow_inf_nan=False)


class Sweep(ConfigModel):
    """A Ray Tune experiment of many trials: experiments x grid x samples (x pretrain checkpoints)."""

    name: str
    description: str = ""
    expect: str = Field("", description="what a good run shows, in words: the report prints it beside the results")
    experiments: list[str | ExperimentRef] = Field(min_length=1)
    overrides: dict[str, Any] = Field(default_factory=dict, description="applied to every experiment")
    grid: dict[str, list[Any]] = Field(default_factory=dict, description="dotted field -> values (all combinations)")
    sample: dict[str, Domain] = Field(default_factory=dict, description="dotted field -> a domain (num_samples draws)")
    num_samples: int = Field(1, ge=1)
    pretrain: PretrainStage | None = None
    max_concurrent_trials: int = Field(ge=1)
    resources_per_trial: Resources = Resources()
    max_failures: MaxFailures = DEFAULT_MAX_FAILURES  # the sweep's trials follow this, not their experiments'
    paper: str = Field("main", description="the section of tune_configs/paper_reported.yaml the report sets beside")

    @model_validator(mode="after")
    def _dimensions(self) -> Sweep:
        for key, values in self.grid.items():
            if not values:
                raise ValueError(f"grid.{key}: give at least one value")
        both = set(self.grid) & set(self.sample)
        if both:
            raise ValueError(f"{sorted(both)[0]}: in both grid and sample")
        return self

    def refs(self) -> list[ExperimentRef]:
        return [ExperimentRef(config=e) if isinstance(e, str) else e for e in self.experiments]


class ResolvedSweep(BaseModel):
    """A validated sweep with its experiments read: what `run_sweep` needs, as plain data."""

    model_config = ConfigDict(frozen=True)

    sweep: Sweep
    source: str
    experiments: dict[str, dict[str, Any]]  # experiment name -> its config (overrides applied)
    labels: dict[str, str]  # experiment name -> label
    needs_init: dict[str, bool]  # experiment name -> fine-tunes the pretrain checkpoint
    pretrain: dict[str, Any] | None  # the pretrain experiment's config
    trials: int
    real_days: int  # over all trials: the progress bar's total

    def trial_experiment(self, params: dict[str, Any], init_from: str | None) -> Experiment:
        """The Experiment one trial runs (params: Tune's resolved config of the trial)."""
        name = params["experiment"]
        dims = {k: v for k, v in params.items() if k not in ("experiment", PRETRAIN_CHECKPOINT)}
        data = deep_merge(self.experiments[name], nested(dims))
        if self.needs_init[name] and init_from is not None:
            data["init_from"] = init_from
        return Experiment.model_validate(data)

    def every_experiment(self, checkpoints: Iterable[str] = ()) -> Iterator[Experiment]:
        """Each experiment at every combination of grid values and sample bounds, fine-tuning each
        of `checkpoints` where it takes `init_from`: every run folder and dataset a trial can name
        (a sampled value lies between the bounds)."""
        chosen = list(checkpoints) or [None]
        for name in self.experiments:
            for values in combinations(self.sweep):
                for init_from in chosen if self.needs_init[name] else [None]:
                    yield self.trial_experiment({"experiment": name, **values}, init_from)


def combinations(sweep: Sweep) -> Iterator[dict[str, Any]]:
    """Every combination of the grid's values and the samples' bounds (validating them validates
    every draw), as dotted field -> value."""
    dims = {**sweep.grid, **{k: d.representatives() for k, d in sweep.sample.items()}}
    for combo in itertools.product(*dims.values()):
        yield dict(zip(dims, combo, strict=True))


def _validate(source: str, where: str, data: dict[str, Any]) -> Experiment:
    return validated(Experiment, data, f"{source}: {where}")


def _where_the_command_runs(data: dict[str, Any], exp: Experiment) -> dict[str, Any]:
    """The experiment's relative folders as its validation made them (absolute where the command
    runs): each trial validates its experiment again in a working folder of its own, where a
    relative `init_from` (`results/pretrain_cql`) or dataset folder would name nothing. Names
    (a shipped pretraining, a shipped dataset) and absolute paths stay as written, so a saved
    sweep that names none is the same as before."""
    given = data.get("init_from")
    if given is not None and exp.init_from != given and not Path(given).is_absolute():
        from rllib_office.pretrained import shipped_pretraining

        if shipped_pretraining(given) is None:
            data = deep_merge(data, {"init_from": exp.init_from})
    if exp.pretrain is not None and exp.pretrain.dataset != data["pretrain"]["dataset"]:
        data = deep_merge(data, {"pretrain": {"dataset": exp.pretrain.dataset}})
    return data


def load_sweep(path: str | Path, overrides: dict[str, Any] | None = None) -> ResolvedSweep:
    """A validated sweep from a YAML (a name in tune_configs/sweeps/ or a path) and overrides."""
    path = config_path(path, SWEEP_DIR, "sweep")
    data = read_config(path)
    if overrides:
        data = deep_merge(data, overrides)
    source = f"sweep {data.get('name', path.stem)!r}"
    sweep = validated(Sweep, data, source)

    experiments: dict[str, dict[str, Any]] = {}
    labels: dict[str, str] = {}
    needs_init: dict[str, bool] = {}
    for i, ref in enumerate(sweep.refs()):
        file = config_path(ref.config, EXPERIMENT_DIR, f"{source}: experiments[{i}]", "experiment", path.parent)
        exp_data = deep_merge(deep_merge(read_config(file), sweep.overrides), ref.overrides)
        exp = _validate(source, f"experiments[{i}] ({file.name})", exp_data)
        if sweep.pretrain is None:  # with a pretrain stage, its checkpoint is every trial's init_from
            exp_data = _where_the_command_runs(exp_data, exp)
        if exp.name in experiments:
            raise ConfigError(f"{source}: experiments[{i}]: experiment {exp.name!r} is listed twice")
        experiments[exp.name] = exp_data
        labels[exp.name] = ref.label or exp.name
        needs_init[exp.name] = exp.init_from is not None

    pretrain = None
    if sweep.pretrain is not None:
        p = sweep.pretrain
        file = config_path(p.experiment, EXPERIMENT_DIR, f"{source}: pretrain.experiment", "experiment", path.parent)
        pretrain = deep_merge(read_config(file), p.overrides)
        pre = _validate(source, "pretrain.experiment", pretrain)
        if pre.pretrain is None:
            raise ConfigError(f"{source}: pretrain.experiment: {pre.name!r} is not a pretraining (kind {pre.kind!r})")
        if not any(needs_init.values()):
            raise ConfigError(
                f"{source}: pretrain: no experiment of the sweep takes `init_from` (leave the pretraining out: "
                "--set pretrain=null)"
            )
        if p.checkpoints != "final" and p.checkpoints > 1 and not all(needs_init.values()):
            plain = next(n for n, v in needs_init.items() if not v)
            raise ConfigError(f"{source}: pretrain.checkpoints: {plain!r} takes no `init_from` to fine-tune")

    # Every combination of grid values and sample bounds must make a valid experiment.
    first = {k: d.representatives()[0] for k, d in sweep.sample.items()}
    real_days = 0
    for name, exp_data in experiments.items():
        for values in combinations(sweep):
            where = "grid/sample " + ", ".join(f"{k}={v!r}" for k, v in values.items())
            exp = _validate(source, f"{where} of {name!r}", deep_merge(exp_data, nested(values)))
            in_grid = all(values[k] == first[k] for k in sweep.sample)  # one draw stands for each sample
            days = exp.day_run
            if days is not None and in_grid:
                real_days += days.real_days
    n_ckpt = 1 if sweep.pretrain is None or sweep.pretrain.checkpoints == "final" else sweep.pretrain.checkpoints
    grid_size = math.prod(len(v) for v in sweep.grid.values())
    trials = len(experiments) * grid_size * sweep.num_samples * n_ckpt
    real_days *= sweep.num_samples * n_ckpt
    return ResolvedSweep(
        sweep=sweep,
        source=str(path.resolve()),
        experiments=experiments,
        labels=labels,
        needs_init=needs_init,
        pretrain=pretrain,
        trials=trials,
        real_days=real_days,
    )
