"""The disagreement filter (Reverse DAgger's `max_disagreement_usd`) and the members' bill spread
it reads (`PlanningEnsemble.cost_spread`), on an ensemble whose spread is known in closed form."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import torch
from ray.rllib.core.columns import Columns

from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.planning.ensemble import ErrorRecord, PlanningEnsemble
from rllib_office.sim.env import OfficeEnv
from rllib_office.sim.office import Office

SMOKE = Path(__file__).resolve().parents[1] / "tune_configs" / "experiments" / "reverse_dagger_sac_smoke.yaml"
MEMBERS = 4
BASE_WH = 120.0  # every member's demand is a multiple of this flat day


def _scale(points: np.ndarray) -> np.ndarray:
    """Each day's step between members: member k predicts (1 + k s) times the flat day, with s
    rising with the day's mean points, so days differ in how much the members disagree."""
    return 0.02 * np.asarray(points, float).mean(axis=1)


class _ScaledMember:
    """A planning model whose prediction is known: (1 + k s(points)) * BASE_WH every hour."""

    def __init__(self, config, k: int) -> None:
        self.config, self.k = config, k

    def predict(self, points: np.ndarray) -> np.ndarray:
        p = np.atleast_2d(points)
        return np.full(p.shape, BASE_WH) * (1.0 + self.k * _scale(p))[:, None]


def _known_spread(office: Office, points: np.ndarray) -> np.ndarray:
    """sd over members of (1 + k s) * bill(flat day) = s * bill(flat day) * sd(0..K-1)."""
    flat = office.outcome(points, np.full(points.shape, BASE_WH)).cost_usd
    return _scale(points) * flat * np.std(np.arange(MEMBERS))


@pytest.fixture(scope="module")
def setting():
    from rllib_office.orchestration.training.algo_config import algorithm_config

    exp = load_experiment(SMOKE)
    cfg = algorithm_config(exp)
    env = OfficeEnv(exp.scenario)
    module = cfg.get_rl_module_spec(spaces={"default_policy": (env.observation_space, env.action_space)}).build()
    member = exp.ensemble_config().member
    ensemble = PlanningEnsemble([_ScaledMember(member, k) for k in range(MEMBERS)])
    return exp, cfg.planning, module, ensemble


@pytest.mark.slow
def test_cost_spread_is_the_members_sd_of_the_days_bill(setting):
    exp, _, _, ensemble = setting
    office = Office(exp.office)
    points = np.random.default_rng(0).uniform(0, exp.office.points_max, (50, 10))
    np.testing.assert_allclose(ensemble.cost_spread(office, points), _known_spread(office, points), rtol=1e-12)


def _sampled(settings: dict, module, ensemble, threshold: float | None, real_days: int):
    from rllib_office.rl.ensemble_mixing import EnsembleMixer

    mixer = EnsembleMixer({**settings, "max_disagreement_usd": threshold})
    mixer.online.ensemble = ensemble
    # A tracked error below error_low_usd: the schedule's full ratio of planning days.
    mixer.online.errors = [ErrorRecord(fit=2, day_from=0, day_to=1, fit_days=1, mae_wh=0.0, rmse_wh=0.0,
                                       usd_per_day_mae=0.0, constant_usd_per_day_mae=1.0)]  # fmt: skip
    torch.manual_seed(0)  # the exploration draws: the same actions with and without the filter
    return mixer, mixer.sample(module, real_days)


def test_the_filter_drops_exactly_the_days_whose_spread_is_above_its_threshold(setting):
    exp, settings, module, ensemble = setting
    office = Office(exp.office)
    real_days = 10
    _, every = _sampled(settings, module, ensemble, None, real_days)
    points = office.points_from_action(every[Columns.ACTIONS])
    spread = _known_spread(office, points)
    threshold = float(np.median(spread))  # half the days above it, half at or below
    above = spread > threshold
    assert 0 < above.sum() < len(spread), spread
    mixer, kept = _sampled(settings, module, ensemble, threshold, real_days)
    for column, values in every.items():
        np.testing.assert_array_equal(kept[column], values[~above], err_msg=column)
    assert mixer.filtered_days == int(above.sum())
    assert mixer.planning_days == int((~above).sum())
    # A threshold above every day's spread keeps them all; below every one, none.
    # (strictly above: at the maximum itself, the code's spread and the closed form's differ by ulps)
    assert _sampled(settings, module, ensemble, float(spread.max()) * (1 + 1e-9), real_days)[0].filtered_days == 0
    none, nothing = _sampled(settings, module, ensemble, float(spread.min()) / 2, real_days)
    assert nothing is None and none.filtered_days == len(spread) and none.planning_days == 0
