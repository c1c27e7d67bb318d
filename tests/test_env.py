"""The gymnasium env: registration, checker, info keys, seeding, and clear errors."""

from __future__ import annotations

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rllib_office  # noqa: F401  (registers the env with gymnasium)
from rllib_office.errors import ConfigError
from rllib_office.sim.env import ENV_ID

INFO_KEYS = {"points", "demand_wh", "energy_kwh", "cost_usd", "co2_kg", "penalty"}


@pytest.mark.parametrize(
    "kwargs",
    [
        {"scenario": "paper"},
        {"scenario": "officelearn-2021"},
        {"scenario": "paper", "response": "linear", "multiplier": 3.0, "people": 7},
        {"scenario": "officelearn-2021", "response": "threshold_exp_2021"},
        {"scenario": "paper", "observation": ["price", "prev_demand", "round_day"], "episode_days": 14},
    ],
)
def test_check_env_passes(kwargs):
    env = gym.make(ENV_ID, **kwargs)
    check_env(env.unwrapped, skip_render_check=True)


@pytest.mark.parametrize(
    "response",
    [
        "linear",
        "sinusoidal",
        "threshold_exp",
        "curtail_shift",
        "linear_2021",
        "sinusoidal_2021",
        "threshold_exp_2021",
        "curtail_shift_2021",
    ],
)
def test_every_response_runs_and_fills_info(response):
    env = gym.make(ENV_ID, scenario="paper", response=response)
    obs, _ = env.reset(seed=0)
    obs2, reward, terminated, truncated, info = env.step(env.action_space.sample())
    assert INFO_KEYS <= set(info)
    assert terminated and not truncated  # one-day episodes, as in the paper
    assert np.isfinite(reward)
    assert info["cost_usd"] == pytest.approx(500 * info["demand_wh"] @ env.unwrapped.scenario.tariff / 1000)
    assert env.observation_space.contains(obs) and env.observation_space.contains(obs2)


def test_observation_is_the_price():
    env = gym.make(ENV_ID, scenario="officelearn-2021")
    obs, _ = env.reset(seed=3)
    np.testing.assert_allclose(obs, [0.103] * 5 + [0.4] * 3 + [0.103] * 2, rtol=1e-6)


def test_multi_day_episode_and_prev_demand():
    env = gym.make(ENV_ID, scenario="paper", observation=["prev_demand", "round_day"], episode_days=3)
    obs, _ = env.reset(seed=0)
    np.testing.assert_array_equal(obs, np.r_[np.ones(10), 0.0])
    a = np.linspace(-1, 1, 10).astype(np.float32)
    for day in range(3):
        obs, _, terminated, _, info = env.step(a)
        assert terminated == (day == 2)
    np.testing.assert_allclose(obs[:10], info["demand_wh"] / env.unwrapped.scenario.baseline, rtol=1e-6)


def test_out_of_range_actions_are_clipped():
    env = gym.make(ENV_ID, scenario="paper").unwrapped
    env.reset(seed=0)
    a = np.array([-3, 2, 0.5, -1, 1, 0, 0, 0, 0, 0], dtype=np.float32)
    info = env.step(a)[4]
    np.testing.assert_allclose(info["points"], 5 * (np.clip(a, -1, 1) + 1))


@pytest.mark.parametrize("bad", [np.full(10, np.nan), np.r_[np.zeros(9), np.inf]])
def test_nan_or_inf_action_is_an_error(bad):
    env = gym.make(ENV_ID, scenario="paper").unwrapped
    env.reset(seed=0)
    with pytest.raises(ConfigError, match="NaN or inf"):
        env.step(bad.astype(np.float32))


def test_wrong_action_shape_is_an_error():
    env = gym.make(ENV_ID, scenario="paper").unwrapped
    env.reset(seed=0)
    with pytest.raises(ConfigError, match=r"expected shape \(10,\)"):
        env.step(np.zeros(9, dtype=np.float32))


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"scenario": "nope"}, "unknown scenario 'nope'"),
        ({"response": "lin"}, "response"),
        ({"people": 0}, "people"),
        ({"bogus": 1}, "unknown override 'bogus'"),
        ({"multiplier": 3.0}, "multiplier"),
        ({"responses": None}, "responses"),
        ({"floor_fraction": 0.99}, "floor_fraction"),
        ({"observation": ["price", "weather"]}, "observation"),
    ],
)
def test_bad_input_is_one_clear_line(kwargs, field):
    with pytest.raises(ConfigError) as exc:
        gym.make(ENV_ID, **kwargs)
    assert field in str(exc.value)
    assert "\n" not in str(exc.value)


def test_fractions_that_do_not_sum_to_one_are_rejected():
    from rllib_office.sim.scenario import load_scenario

    base = load_scenario("paper").model_dump()["responses"]
    bad = {**base, "curtail_shift": {**base["curtail_shift"], "shift": 0.5}}
    with pytest.raises(ConfigError, match=r"responses.curtail_shift.*must be 1"):
        load_scenario("paper", responses=bad)
    negative = {**base, "curtail_shift": {**base["curtail_shift"], "fixed": -0.1, "shift": 0.8}}
    with pytest.raises(ConfigError, match="fixed must be >= 0"):
        load_scenario("paper", responses=negative)


def test_reset_rejects_options():
    env = gym.make(ENV_ID).unwrapped
    with pytest.raises(ConfigError, match="unknown options"):
        env.reset(options={"x": 1})


def test_registered_with_rllib():
    from ray.tune.registry import ENV_CREATOR, _global_registry

    from rllib_office.rl.sac import OfficeSACConfig

    OfficeSACConfig()  # the suite's algorithm config registers the envs with Tune
    assert _global_registry.contains(ENV_CREATOR, ENV_ID)
    env = _global_registry.get(ENV_CREATOR, ENV_ID)({"scenario": "officelearn-2021"})
    assert env.scenario.name == "officelearn-2021"


def test_nested_overrides_change_one_parameter_and_name_a_typo():
    from rllib_office.sim.scenario import load_scenario

    base = load_scenario("paper")
    one = load_scenario("paper", responses={"curtail_shift": {"shift": 0.2, "fixed": 0.5}})
    got, want = one.model_dump()["responses"], base.model_dump()["responses"]
    assert got["curtail_shift"]["shift"] == 0.2 and got["curtail_shift"]["curtail"] == want["curtail_shift"]["curtail"]
    assert {k: v for k, v in got.items() if k != "curtail_shift"} == {
        k: v for k, v in want.items() if k != "curtail_shift"
    }
    with pytest.raises(ConfigError, match=r"responses.curtail_shift.shft: unknown field; did you mean 'shift'\?"):
        load_scenario("paper", responses={"curtail_shift": {"shft": 0.2}})
