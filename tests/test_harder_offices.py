"""The harder offices (docs/simulator.md, "Harder offices"): noisy workers, a mixed office, real-time prices.

Their seeding, the noisy office's expectation, the rtp office's per-profile oracle against the
best fixed points vector, the mixed office's kernel and oracle, the checker, one-line errors,
and the rtp dataset's variants. Figures that take an exhaustive search are computed once per
module into a private cache folder (the cache is part of what is tested).
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import rllib_office  # noqa: F401  (registers the env)
from rllib_office.errors import ConfigError
from rllib_office.sim import baselines as bl
from rllib_office.sim.baseline_cache import content_hash
from rllib_office.sim.env import ENV_ID, OfficeEnv
from rllib_office.sim.office import Office
from rllib_office.sim.oracle import OracleSettings
from rllib_office.sim.scenario import load_scenario

OFFICES = ["officelearn-2021-noisy", "mixed-office", "officelearn-2021-rtp"]
RANKED_2021 = np.array([5, 6, 7, 8, 0, 2, 3, 4, 1, 9]) * 10 / 9  # the spec's optimal ordering
ORACLE_2021, FLAT_2021, TOU_2021 = 41.97275, 134.2425, 75.88
TYPES = ["curtail_shift_2021", "linear_2021", "sinusoidal_2021", "threshold_exp_2021"]
ZERO_SHARES = dict.fromkeys(TYPES, 0.0)  # overrides merge key by key: a share of 0 drops a type


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    """A private baselines cache for this module (never the user's)."""
    path = tmp_path_factory.mktemp("cache")
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("RLLIB_OFFICE_CACHE_DIR", str(path))
        yield path


@pytest.fixture(scope="module")
def rtp_baselines(cache):
    return bl.all_baselines(load_scenario("officelearn-2021-rtp"))


def _days(scenario: str, seed: int, n: int = 30) -> tuple[np.ndarray, np.ndarray]:
    """n one-day episodes from reset(seed): (observations, costs)."""
    env = gym.make(ENV_ID, scenario=scenario)
    actions = np.random.default_rng(123).uniform(-1, 1, (n, 10)).astype(np.float32)
    obs, _ = env.reset(seed=seed)
    seen, costs = [], []
    for a in actions:
        seen.append(obs)
        obs, _, terminated, _, info = env.step(a)
        costs.append(info["cost_usd"])
        if terminated:
            obs, _ = env.reset()
    return np.array(seen), np.array(costs)


@pytest.mark.parametrize("scenario", OFFICES)
def test_same_seed_same_days(scenario):
    a, b = _days(scenario, 7), _days(scenario, 7)
    np.testing.assert_array_equal(a[0], b[0])
    np.testing.assert_array_equal(a[1], b[1])


@pytest.mark.parametrize("scenario", ["officelearn-2021-noisy", "officelearn-2021-rtp"])
def test_different_seeds_differ(scenario):
    a, b = _days(scenario, 7), _days(scenario, 8)
    assert not np.array_equal(a[1], b[1])
    if scenario.endswith("rtp"):
        assert not np.array_equal(a[0], b[0])  # the days' prices differ


def test_mixed_office_is_deterministic_across_seeds():
    """Its workers are drawn once (people_seed), not by the env: every seed sees the same office."""
    np.testing.assert_array_equal(_days("mixed-office", 7)[1], _days("mixed-office", 8)[1])


@pytest.mark.parametrize("scenario", OFFICES)
def test_check_env_passes(scenario):
    check_env(gym.make(ENV_ID, scenario=scenario).unwrapped, skip_render_check=True)


# -- noisy ----------------------------------------------------------------------------------------
def test_noisy_expected_cost_is_the_spec_derivation():
    office = Office(load_scenario("officelearn-2021-noisy"))
    expected = float(office.cost_per_day(RANKED_2021[None, :])[0])
    assert expected == pytest.approx(0.9 * ORACLE_2021 + 0.1 * FLAT_2021, abs=1e-4)


@pytest.mark.parametrize("points", [RANKED_2021, np.full(10, 5.0), np.linspace(0, 10, 10)])
def test_noisy_mean_converges_to_the_expected_cost(points):
    office = Office(load_scenario("officelearn-2021-noisy"))
    n = 20_000
    realized = office.evaluate(np.tile(points, (n, 1)), rng=np.random.default_rng(0)).cost_usd
    expected = float(office.cost_per_day(points[None, :])[0])
    se = realized.std(ddof=1) / math.sqrt(n)
    assert realized.std() > 1.0  # really noisy
    assert abs(realized.mean() - expected) < 4 * se, (realized.mean(), expected, se)


def test_noisy_env_days_average_to_the_expected_cost():
    """The env's own steps (its seeded generator), not only the batched path."""
    env = gym.make(ENV_ID, scenario="officelearn-2021-noisy")
    action = (RANKED_2021 / 5 - 1).astype(np.float32)
    env.reset(seed=0)
    costs = []
    for _ in range(3000):
        _, _, _, _, info = env.step(action)
        costs.append(info["cost_usd"])
        env.reset()
    costs = np.array(costs)
    expected = 0.9 * ORACLE_2021 + 0.1 * FLAT_2021
    assert abs(costs.mean() - expected) < 4 * costs.std(ddof=1) / math.sqrt(len(costs))


@pytest.mark.slow
def test_noisy_baselines_expected_and_realized(cache):
    base = bl.all_baselines(load_scenario("officelearn-2021-noisy"))
    assert base["oracle"].usd_per_day == pytest.approx(0.9 * ORACLE_2021 + 0.1 * FLAT_2021, abs=1e-4)
    assert base["tou"].usd_per_day == pytest.approx(0.9 * TOU_2021 + 0.1 * FLAT_2021, abs=0.01)
    assert base["flat"].usd_per_day == pytest.approx(FLAT_2021, abs=1e-4)
    for r in base.values():
        assert abs(r.realized_usd_per_day - r.usd_per_day) < 4 * r.realized_se_usd_per_day


# -- rtp ------------------------------------------------------------------------------------------
def test_rtp_catalogue_is_the_spec():
    s = load_scenario("officelearn-2021-rtp")
    cat = s.tariff_catalogue
    assert cat.shape == (20, 10)
    for g in cat:
        peak = np.flatnonzero(g == g.max())
        assert len(peak) == 3 and peak[0] in (3, 4, 5, 6) and np.all(np.diff(peak) == 1)
        assert 0.30 <= g.max() <= 0.50 and 0.08 <= g.min() <= 0.13
    assert len({tuple(g) for g in cat}) == 20


def test_rtp_observation_is_the_days_prices():
    env = gym.make(ENV_ID, scenario="officelearn-2021-rtp")
    cat = env.unwrapped.scenario.tariff_catalogue
    obs, _ = env.reset(seed=1)
    seen = set()
    for _ in range(200):
        _, _, _, _, info = env.step(env.action_space.sample())
        k = info["profile"]
        np.testing.assert_array_equal(obs, cat[k].astype(np.float32))
        assert info["cost_usd"] == pytest.approx(500 * info["demand_wh"] @ cat[k] / 1000)
        seen.add(k)
        obs, _ = env.reset()
    assert len(seen) == 20


def test_rtp_oracle_beats_tou_on_every_profile_and_fixed_points_are_worse(rtp_baselines):
    rows = rtp_baselines["oracle"].search["per_profile"]
    assert len(rows) == 20
    for r in rows:
        assert r["oracle"] < r["tou"] - 1.0, r
        assert r["oracle"] <= r["best_fixed"] + 1e-9, r
    oracle, fixed = rtp_baselines["oracle"].usd_per_day, rtp_baselines["best_fixed"].usd_per_day
    print(f"\nrtp: per-profile oracle ${oracle:.2f}/day, best fixed points vector ${fixed:.2f}/day")
    assert fixed - oracle > 2.0  # reading the day's prices is worth dollars a day
    assert oracle == pytest.approx(np.mean([r["oracle"] for r in rows]))


def test_rtp_best_fixed_vector_is_searched(rtp_baselines):
    """No single vector among the per-profile optima does better over the catalogue."""
    s = load_scenario("officelearn-2021-rtp")
    office = Office(load_scenario(s, tariffs=None, tariff_usd_per_kwh=s.tariff_catalogue[0].tolist()))
    fixed = rtp_baselines["best_fixed"].usd_per_day
    cat = s.tariff_catalogue
    rows = rtp_baselines["oracle"].search["per_profile"]
    assert len(rows) == len(cat)
    candidates = [np.asarray(r["oracle_points"]) for r in rows]  # every profile's own optimum
    for p in [np.asarray(rtp_baselines["best_fixed"].points), RANKED_2021, *candidates]:
        mean = np.mean([office.evaluate(p, tariff=g).cost_usd[0] for g in cat])
        assert mean >= fixed - 1e-9


def test_rtp_baselines_are_cached_by_content(cache, rtp_baselines, monkeypatch):
    s = load_scenario("officelearn-2021-rtp")
    files = list((cache / "baselines").glob("*.json"))
    assert any(f.stem == content_hash(s, OracleSettings()) for f in files)

    def no_search(*args, **kwargs):
        raise AssertionError("computed again instead of read from the cache")

    monkeypatch.setattr(bl, "_compute_baselines", no_search)
    again = bl.all_baselines(s)
    assert {k: v.as_dict() for k, v in again.items()} == {k: v.as_dict() for k, v in rtp_baselines.items()}
    other = load_scenario(s, tariffs={"catalogue_seed": 1})
    assert content_hash(other, OracleSettings()) != content_hash(s, OracleSettings())
    with pytest.raises(AssertionError, match="computed again"):
        bl.all_baselines(other)


# -- mixed ----------------------------------------------------------------------------------------
def test_mixed_office_workers():
    office = Office(load_scenario("mixed-office"))
    w = office.workers
    assert w.baseline.shape == (500, 10) and len(np.unique(w.baseline[:, 0])) == 500
    assert {name: rows.stop - rows.start for name, rows, _ in w.groups} == {
        "curtail_shift_2021": 200,
        "linear_2021": 100,
        "sinusoidal_2021": 100,
        "threshold_exp_2021": 100,
    }
    assert 5 <= w.multiplier.min() and w.multiplier.max() <= 15 and w.multiplier.std() > 2


@pytest.mark.parametrize("response", TYPES)
def test_mixed_kernel_matches_the_single_type_office(response):
    """One type at one multiplier: exactly the heterogeneous office of that type."""
    mixed = load_scenario(
        "mixed-office", mix={"shares": {**ZERO_SHARES, response: 1.0}, "multiplier_low": 10.0, "multiplier_high": 10.0}
    )
    assert [name for name, _, _ in Office(mixed).workers.groups] == [response]
    single = load_scenario("mixed-office", mix=None, response=response)
    p = np.random.default_rng(0).uniform(0, 10, (50, 10))
    np.testing.assert_array_equal(Office(mixed).evaluate(p).demand_wh, Office(single).evaluate(p).demand_wh)


def test_mixed_workers_use_their_own_multiplier():
    """Worker j of a one-type mixed office responds as the single-type office at multiplier m_j."""
    mixed = load_scenario("mixed-office", mix={"shares": {**ZERO_SHARES, "linear_2021": 1.0}})
    office = Office(mixed)
    p = np.random.default_rng(1).uniform(0, 10, (5, 10))
    d = office._respond(p, office.workers)
    for j in (0, 7, 499):
        m = float(office.workers.multiplier[j])
        single = Office(load_scenario("mixed-office", mix=None, response="linear_2021", multiplier=m))
        np.testing.assert_array_equal(d[:, j], single._respond(p, single.workers)[:, j])


def test_mixed_oracle_is_a_cma_search_below_tou():
    office = Office(load_scenario("mixed-office"))
    settings = OracleSettings(cma_restarts=3, cma_generations=60)
    r = bl.oracle(office, settings)
    tou = bl.tou(office).usd_per_day
    assert r.search["method"].startswith("CMA-ES")
    assert r.search["evaluations"] > 1000
    assert r.usd_per_day < tou - 10
    assert r.search["best_with_half_the_starts_usd_per_day"] >= r.usd_per_day
    assert float(office.cost_per_day(np.array([r.points]))[0]) == pytest.approx(r.usd_per_day)


# -- errors and overrides -------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("scenario", "overrides", "field"),
    [
        ("officelearn-2021-noisy", {"noise": {"sigma": -1.0}}, "noise.sigma"),
        ("officelearn-2021-noisy", {"noise": {"ignore_probability": 1.5}}, "noise.ignore_probability"),
        ("officelearn-2021-noisy", {"noise": {"sigmaa": 0.1}}, "sigmaa"),
        ("officelearn-2021-rtp", {"tariffs": {"peak_starts": [9]}}, "peak_starts"),
        ("officelearn-2021-rtp", {"tariffs": {"peak_usd_per_kwh": [0.5, 0.3]}}, "peak_usd_per_kwh"),
        ("officelearn-2021-rtp", {"tariffs": {"profiles": 0}}, "tariffs.profiles"),
        ("officelearn-2021-rtp", {"tariff_usd_per_kwh": [0.1] * 10}, "tariff_usd_per_kwh"),
        ("mixed-office", {"mix": {"shares": ZERO_SHARES}}, "shares"),
        ("mixed-office", {"mix": {"shares": {"linear_2021": -1.0}}}, "shares"),
        ("mixed-office", {"mix": {"shares": {"linear_2022": 1.0}}}, "linear_2022"),
        ("mixed-office", {"mix": {"multiplier_low": 20.0}}, "multiplier_low"),
        ("mixed-office", {"mix": None}, "mix"),
        ("mixed-office", {"multiplier": 3.0}, "multiplier"),
    ],
)
def test_bad_parameters_are_one_line_errors(scenario, overrides, field):
    with pytest.raises(ConfigError) as err:
        gym.make(ENV_ID, scenario=scenario, **overrides)
    msg = str(err.value)
    assert "\n" not in msg and field in msg, msg


def test_overrides_merge_into_the_new_sections():
    env = OfficeEnv("officelearn-2021-noisy", noise={"sigma": 0.3})
    assert env.scenario.noise.sigma == 0.3 and env.scenario.noise.ignore_probability == 0.1
    env = OfficeEnv("officelearn-2021-rtp", tariffs={"profiles": 5})
    assert env.scenario.tariff_catalogue.shape == (5, 10)
    quiet = OfficeEnv("officelearn-2021-noisy", noise=None)
    assert _first_cost(quiet) == _first_cost(OfficeEnv("officelearn-2021"))


def _first_cost(env: OfficeEnv) -> float:
    env.reset(seed=0)
    return env.step(np.zeros(10, np.float32))[4]["cost_usd"]


# -- the rtp dataset ------------------------------------------------------------------------------
def test_rtp_dataset_variants_have_their_own_prices():
    from rllib_office.data.config import load_dataset_config
    from rllib_office.data.plan import plan_variants
    from rllib_office.data.transitions import variant_days

    config = load_dataset_config("rtp_smoke")
    base = config.source_scenario()
    variants = plan_variants(config, base)
    assert len(variants) == 60 and all(v.tariff_seed is not None for v in variants)
    envs = [OfficeEnv(v.scenario(base)) for v in variants[:5]]
    assert all(e.observation_space == envs[0].observation_space for e in envs)
    obs = [variant_days(e, np.zeros((4, 10), np.float32)).obs for e in envs]
    assert len({tuple(o) for o in obs}) == 5  # five variants, five price profiles
    assert load_dataset_config("rtp").counts_per_response() == {
        "linear_2021": 256_000,
        "sinusoidal_2021": 256_000,
        "threshold_exp_2021": 256_000,
    }


@pytest.mark.parametrize(
    ("overrides", "field"),
    [
        ({"tariff_per_variant": False}, "tariff_per_variant"),
        ({"scenario": "officelearn-2021"}, "tariff_per_variant"),
        ({"scenario": "officelearn-2021-noisy", "tariff_per_variant": False}, "noisy"),
    ],
)
def test_rtp_dataset_config_errors(overrides, field):
    from rllib_office.data.config import load_dataset_config

    with pytest.raises(ConfigError) as err:
        load_dataset_config("rtp_smoke", **overrides)
    assert "\n" not in str(err.value) and field in str(err.value), str(err.value)
