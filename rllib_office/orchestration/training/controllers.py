"""The one registry of controller kinds: each experiment kind -> how its controller is built
(a `rllib_office.control.controller.Controller`), and the scores only that kind has.

The trial builds every controller here and otherwise knows only the seam; so does the scorer. A
new kind is its room (rllib_office.<kind's package>) and one entry below, beside its needs in
the experiment schema (`config.experiment.NEEDS`, whose keys a test holds equal to these).
"""

from __future__ import annotations

import functools
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from rllib_office.control.controller import Controller
from rllib_office.orchestration.config.experiment import BLACKBOX_KINDS, NEEDS, NO_SAC_KINDS, PLANNING_DATA, Experiment
from rllib_office.orchestration.training.resolve import ResolvedExperiment
from rllib_office.sim.scenario import Scenario


@dataclass(frozen=True)
class ControllerKind:
    """How a kind's controller is built, and the scores of its own beside the common ones."""

    build: Callable[[ResolvedExperiment], Controller]
    extra_scores: Callable[[Experiment, Scenario, float], dict[str, Any]] | None = None


def _sac(run: ResolvedExperiment) -> Controller:
    """The suite's SAC (an RLlib Algorithm), with what the run reads resolved to this node."""
    from rllib_office.orchestration.training.algo_config import algorithm_config
    from rllib_office.orchestration.training.resolve import local_checkpoint

    init = str(local_checkpoint(run.init_checkpoint)) if run.init_checkpoint else None
    return algorithm_config(run.experiment, init_weights=init, replay_dataset=run.replay_dataset).build_algo()


def _blackbox(run: ResolvedExperiment) -> Controller:
    """An Optuna search run day by day (no Ray, no torch)."""
    from rllib_office.blackbox.controller import BlackBoxController

    return BlackBoxController(run.experiment.blackbox_run())


def _model_predictive(run: ResolvedExperiment) -> Controller:
    """The online ensemble's planned days (rllib_office.planning.model_predictive; no Ray)."""
    from rllib_office.planning.model_predictive import model_predictive_controller

    exp = run.experiment
    prior = None
    if exp.model_predictive.prior is not None:  # the pretrained policy's action per tariff, made the first day
        prior = functools.partial(_prior_table, exp.model_predictive.prior, exp.office)
    return model_predictive_controller(exp.model_predictive, exp.model_predictive_ensemble(), exp, exp.seed, prior)


def _prior_table(bundle: str, scenario: Scenario) -> Any:
    """rl.prior.prior_actions (RLlib, in rl/), imported only when the table is made: a restored
    policy keeps its table, and its process never loads RLlib."""
    from rllib_office.rl.prior import prior_actions

    return prior_actions(bundle, scenario)


def _composite_bo(run: ResolvedExperiment) -> Controller:
    """The demand GP's planned days (rllib_office.planning.composite_bo; BoTorch, no Ray)."""
    from rllib_office.planning.composite_bo import composite_bo_controller

    exp = run.experiment
    return composite_bo_controller(exp.composite_bo, exp, exp.seed)


def _screened_policy(run: ResolvedExperiment) -> Controller:
    """A trained policy's deterministic days through the model screen (rllib_office.rl.screened_policy:
    RLlib's module, loaded on the first day it is needed, and torch; no Ray started)."""
    from rllib_office.orchestration.training.resolve import local_checkpoint, trained_networks
    from rllib_office.rl.screened_policy import screened_policy_controller

    exp = run.experiment
    field = f"experiment {exp.name!r}: init_from"
    networks = trained_networks(exp, field)
    checkpoint = str(local_checkpoint(run.init_checkpoint))
    return screened_policy_controller(
        exp.screened_policy, exp.screened_policy_ensemble(), exp, exp.seed, checkpoint, networks, field
    )


def _data_days_scores(exp: Experiment, scenario: Scenario, tou_usd_per_day: float) -> dict[str, Any]:
    """DAgger's random planning-model data days are billed outside SAC: what they cost."""
    from rllib_office.orchestration.scoring import data_days_account  # pandas: not for a controller's build

    return {"data_days_account": data_days_account(exp, scenario, tou_usd_per_day)}


def _entry(kind: str) -> ControllerKind:
    """A kind's entry; a kind without `sac` that no line here names is refused (never served
    by SAC: a new kind must say which controller it is)."""
    if kind in BLACKBOX_KINDS:
        return ControllerKind(_blackbox)
    if kind == "model_predictive":
        return ControllerKind(_model_predictive)
    if kind == "composite_bo":
        return ControllerKind(_composite_bo)
    if kind == "screened_policy":
        return ControllerKind(_screened_policy)
    if kind in NO_SAC_KINDS:
        raise ValueError(f"experiment kind {kind!r} takes no `sac` and has no controller in the registry")
    return ControllerKind(_sac, _data_days_scores if PLANNING_DATA.get(kind) == "random" else None)


CONTROLLERS: dict[str, ControllerKind] = {kind: _entry(kind) for kind in NEEDS}


def build_controller(run: ResolvedExperiment) -> Controller:
    """The controller of the run's experiment kind."""
    return CONTROLLERS[run.experiment.kind].build(run)


def extra_scores(exp: Experiment, scenario: Scenario, tou_usd_per_day: float) -> dict[str, Any]:
    """The scores only this experiment's kind has (none for most)."""
    extra = CONTROLLERS[exp.kind].extra_scores
    return {} if extra is None else extra(exp, scenario, tou_usd_per_day)
