"""The planning model (fit, error, save/load, seeds), its environment and the mixing schedule.

No Ray here: the planning package is pure torch and numpy.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
import torch

from rllib_office.errors import ConfigError
from rllib_office.planning import PLANNING_ENV_ID
from rllib_office.planning.config import load_planning_config
from rllib_office.planning.env import PlanningEnv
from rllib_office.planning.fit import office_of, prediction_errors, random_days, train_planning_model
from rllib_office.planning.model import load_planning_model
from rllib_office.planning.schedule import BlendSchedule
from rllib_office.sim.env import OfficeEnv


@pytest.fixture(scope="module")
def model():
    """The paper's model (1000 data days, 256 held out), fewer epochs to keep the test short."""
    return train_planning_model(load_planning_config("planning_model", {"max_epochs": 300, "patience_epochs": 100}))


@pytest.fixture(scope="module")
def smoke_config():
    return load_planning_config("planning_model_smoke")


def test_beats_the_constant_prediction_on_heldout_and_fresh_days(model):
    r = model.report
    assert r["fit_days"] + r["heldout_days"] == model.config.data_days == 1000
    for part in ("heldout", "test"):
        fitted, constant = r[part]["model"], r[part]["constant"]
        assert fitted["mae_wh"] < 0.75 * constant["mae_wh"], (part, fitted, constant)
        assert fitted["usd_per_day_mae"] < 0.75 * constant["usd_per_day_mae"], (part, fitted, constant)
    # The report's figures are what the model predicts: recompute the fresh-day error.
    office = office_of(model.config)
    points, demand = random_days(office, 300, np.random.default_rng(123))
    again = prediction_errors(model.predict(points), office, points, demand)
    assert again["mae_wh"] == pytest.approx(r["test"]["model"]["mae_wh"], rel=0.25)


def test_predictions_stay_in_the_training_range_and_bills_positive(model, tmp_path):
    """Far outside the data an MLP extrapolates freely: each hour is clipped to the training
    days' range. Over the whole action box (corners included) the fitted model's bills stay
    positive; a model that predicts a bill <= 0 stops the planning env with a clear error."""
    rng = np.random.default_rng(7)
    wild = rng.uniform(-1e3, 1e3, (256, 10))
    demand = model.predict(wild)
    assert np.all(demand >= model.y_min.numpy() - 1e-4) and np.all(demand <= model.y_max.numpy() + 1e-4)
    office = office_of(model.config)
    box = np.concatenate([rng.uniform(0, 10, (4096, 10)), 10.0 * rng.integers(0, 2, (4096, 10))])
    outcome = office.outcome(box, model.predict(box))
    assert np.all(outcome.cost_usd > 0) and np.all(np.isfinite(outcome.reward))

    env = PlanningEnv(model)
    env.reset(seed=0)
    broken = load_planning_model(model.save(tmp_path / "broken"))
    with torch.no_grad():
        broken.y_max.fill_(-1.0)
        broken.y_min.fill_(-2.0)
    env.model = broken
    with pytest.raises(ValueError, match=r"predicts a bill of \$-.* <= 0"):
        env.step(np.zeros(10, dtype=np.float32))


def test_saved_model_reloads_with_its_metadata(model, tmp_path):
    folder = model.save(tmp_path / "pm")
    back = load_planning_model(folder)
    points = office_of(model.config).points_from_action(np.random.default_rng(0).uniform(-1, 1, (64, 10)))
    np.testing.assert_array_equal(back.predict(points), model.predict(points))
    assert back.config == model.config and back.report == model.report
    with pytest.raises(ConfigError, match="holds no metadata.json"):
        load_planning_model(tmp_path / "nothing")


def test_seed_decides_the_fit_and_the_caller_rng_is_untouched(smoke_config):
    torch.manual_seed(7)
    before = torch.rand(1)
    torch.manual_seed(7)
    a = train_planning_model(smoke_config)
    assert torch.rand(1) == before  # fitting forks the global RNG
    b = train_planning_model(smoke_config)
    c = train_planning_model(smoke_config.model_copy(update={"seed": smoke_config.seed + 1}))
    for k, v in a.state_dict().items():
        torch.testing.assert_close(v, b.state_dict()[k])
    assert not torch.equal(a.net[0].weight, c.net[0].weight)


def test_planning_env_has_the_target_spaces_and_rewards_predicted_energy(model, tmp_path):
    target = OfficeEnv(model.config.scenario)
    env = gym.make(PLANNING_ENV_ID, model=str(model.save(tmp_path / "pm"))).unwrapped
    assert isinstance(env, PlanningEnv)
    assert env.observation_space == target.observation_space and env.action_space == target.action_space
    obs, _ = env.reset(seed=0)
    np.testing.assert_array_equal(obs, target.reset(seed=0)[0])
    action = np.linspace(-1, 1, 10, dtype=np.float32)
    _, reward, terminated, _, info = env.step(action)
    points = target.office.points_from_action(action[None])
    predicted = model.predict(points)
    want = target.office.outcome(points, predicted)
    np.testing.assert_allclose(info["demand_wh"], predicted[0])
    assert reward == pytest.approx(want.reward[0]) and info["cost_usd"] == pytest.approx(want.cost_usd[0])
    assert terminated  # one-day episodes, as the target's
    real = target.step(action)[1]
    assert reward != real  # the model's belief, not the simulator's day


def test_planning_env_on_real_time_prices_bills_each_days_drawn_tariff(model):
    """A real-time-price office's planning days: the observation is the day's drawn profile and
    the predicted demand is billed at it (not at one fixed tariff)."""
    env = PlanningEnv(model, scenario="officelearn-2021-rtp")
    catalogue = env.scenario.tariff_catalogue
    obs, _ = env.reset(seed=0)
    action = np.linspace(-1, 1, 10, dtype=np.float32)
    seen = set()
    for _ in range(6):
        np.testing.assert_allclose(obs, env.day_tariff().astype(np.float32))  # the day's price is what is shown
        next_obs, reward, terminated, _, info = env.step(action)
        points = env.office.points_from_action(action[None])
        want = env.office.outcome(points, model.predict(points), catalogue[info["profile"]])
        assert info["cost_usd"] == pytest.approx(want.cost_usd[0]) and reward == pytest.approx(want.reward[0])
        seen.add(info["profile"])
        obs = env.reset()[0] if terminated else next_obs
    assert len(seen) > 1


def test_planning_env_is_in_tunes_registry(model, tmp_path):
    from ray.tune.registry import ENV_CREATOR, _global_registry

    from rllib_office.rl.registration import register

    register()  # what every OfficeSACConfig does

    make = _global_registry.get(ENV_CREATOR, PLANNING_ENV_ID)
    env = make({"model": str(model.save(tmp_path / "pm"))})
    assert isinstance(env, PlanningEnv)


def test_schedule_is_floor_of_a_geometric_ratio():
    s = BlendSchedule(initial_ratio=10, decay=0.99)
    m = 10.0
    for i in range(1, 400):  # Alg. 1's recursion, against the closed form
        assert s.planning_days(i, 10) == math.floor(m + 1e-9) * 10, i
        m *= 0.99
    assert [s.planning_days(i, 10) for i in (1, 2, 11, 12)] == [100, 90, 90, 80]
    assert s.planning_days(230, 10) == 10 and s.planning_days(231, 10) == 0  # 10 * 0.99^230 < 1
    with pytest.raises(ValueError):
        BlendSchedule(initial_ratio=10, decay=1.5)


@pytest.mark.parametrize(
    "overrides, field",
    [({"bogus": 1}, "bogus: unknown field"), ({"heldout_days": 1000}, "heldout_days"), ({"lr": -1}, "lr")],
)
def test_bad_planning_config_is_one_line(overrides, field):
    with pytest.raises(ConfigError) as exc:
        load_planning_config("planning_model", overrides)
    assert field in str(exc.value) and "\n" not in str(exc.value)
