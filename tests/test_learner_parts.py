"""The SAC learner's own parts: polyak after every gradient step, Adam's betas, the temperature
(log_alpha) through save/restore and `init_from`, and fresh when asked."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import torch
from ray.rllib.core import DEFAULT_MODULE_ID
from ray.rllib.core.columns import Columns

from rllib_office.orchestration.config.experiment import Experiment, load_experiment
from rllib_office.orchestration.training.algo_config import algorithm_config
from rllib_office.rl.replay import learner_batch
from rllib_office.sim.env import OfficeEnv

EXPERIMENTS = Path(__file__).resolve().parents[1] / "tune_configs" / "experiments"
BETAS = (0.5, 0.95)  # not Adam's default (0.9, 0.999): a learner that drops them fails
EPISODE_DAYS = 5  # multi-day episodes: the TD targets read the target critics


def _experiment(**sac) -> Experiment:
    overrides = {
        "scenario_overrides": {"episode_days": EPISODE_DAYS},
        "sac": {"hidden": [16, 16], "batch_size": 32, "adam_betas": list(BETAS), "alpha_lr": 0.05, **sac},
    }
    return load_experiment(EXPERIMENTS / "online_sac_smoke.yaml", overrides)


def _multi_day_batch(exp: Experiment, n: int, seed: int = 0):
    """n transitions of random days in episodes of EPISODE_DAYS days (only each last day terminates)."""
    env = OfficeEnv(exp.scenario, **exp.scenario_overrides)
    rng = np.random.default_rng(seed)
    obs, _ = env.reset(seed=seed)
    cols = {k: [] for k in (Columns.OBS, Columns.ACTIONS, Columns.REWARDS, Columns.NEXT_OBS, Columns.TERMINATEDS)}
    for _ in range(n):
        a = rng.uniform(-1, 1, 10).astype(np.float32)
        nxt, r, terminated, _, _ = env.step(a)
        for k, v in zip(cols, (obs, a, r, nxt, terminated), strict=True):
            cols[k].append(v)
        obs = env.reset()[0] if terminated else nxt
    columns = {k: np.asarray(v, np.bool_ if k == Columns.TERMINATEDS else np.float32) for k, v in cols.items()}
    assert 0 < columns[Columns.TERMINATEDS].mean() < 0.5  # most rows bootstrap from the target critics
    return learner_batch(columns)


def _learner(algo):
    return algo.learner_group._learner


def _log_alpha(algo) -> float:
    return float(_learner(algo).curr_log_alpha[DEFAULT_MODULE_ID].detach())


@pytest.fixture(scope="module")
def trained(ray_session, tmp_path_factory):
    """An algorithm after some updates on multi-day episodes, and its checkpoint."""
    exp = _experiment()
    algo = algorithm_config(exp).build_algo()
    algo.learner_group.update(
        batch=_multi_day_batch(exp, 8 * 32), minibatch_size=32, num_epochs=1, shuffle_batch_per_epoch=False
    )
    ckpt = tmp_path_factory.mktemp("learner") / "ckpt"
    algo.save_to_path(str(ckpt))
    yield exp, algo, ckpt
    algo.stop()


def test_an_algorithm_built_outside_tune_writes_nothing_to_ray_results(ray_session):
    """Every trial builds its SAC inside its trainable, where Ray's Trainable would give it an
    empty folder in ~/ray_results: the suite's is a temporary folder, gone when it stops."""
    from ray.train.constants import DEFAULT_STORAGE_PATH

    algo = algorithm_config(_experiment()).build_algo()
    logdir = Path(algo.logdir)
    assert Path(DEFAULT_STORAGE_PATH) not in logdir.parents and logdir.is_dir()
    algo.stop()
    assert not logdir.exists()


def test_targets_follow_every_gradient_step_on_multi_day_episodes(ray_session):
    """After K minibatches in one update call, each target is the polyak recursion over the K
    critics: t_k = (1 - tau) t_{k-1} + tau q_k (not one step with q_K, RLlib's once per call)."""
    tau, k_steps, batch = 0.3, 4, 32
    exp = _experiment(tau=tau, batch_size=batch)
    algo = algorithm_config(exp).build_algo()
    try:
        module = _learner(algo).module[DEFAULT_MODULE_ID].unwrapped()
        pairs = module.get_target_network_pairs()
        mains = [p for main, _ in pairs for p in main.parameters()]
        targets = [p for _, target in pairs for p in target.parameters()]
        assert len(pairs) == 4  # encoder and head of the critic and of its twin
        expected = [t.detach().clone() for t in targets]
        seen = []

        def after_step(*_):  # the critics after each minibatch's steps (the last optimizer to step)
            seen.append([m.detach().clone() for m in mains])

        optimizers = dict(_learner(algo).get_optimizers_for_module(DEFAULT_MODULE_ID))
        hook = list(optimizers.values())[-1].register_step_post_hook(after_step)
        algo.learner_group.update(
            batch=_multi_day_batch(exp, k_steps * batch, seed=1),
            minibatch_size=batch,
            num_epochs=1,
            shuffle_batch_per_epoch=False,
        )
        hook.remove()
        assert len(seen) == k_steps
        for critic in seen:
            expected = [(1 - tau) * t + tau * q for t, q in zip(expected, critic, strict=True)]
        for want, got in zip(expected, targets, strict=True):
            torch.testing.assert_close(got.detach(), want, rtol=1e-5, atol=1e-6)
        once = [(1 - tau) * t + tau * q for t, q in zip([t.detach() for t in targets], seen[-1], strict=True)]
        assert any(not torch.allclose(a, b) for a, b in zip(once, targets, strict=True))  # the test can tell
    finally:
        algo.stop()


def test_every_optimizer_takes_the_configured_adam_betas(trained):
    _, algo, _ = trained
    optimizers = dict(_learner(algo).get_optimizers_for_module(DEFAULT_MODULE_ID))
    assert set(optimizers) == {"qf", "qf_twin", "policy", "alpha"}
    for optim in optimizers.values():
        assert isinstance(optim, torch.optim.Adam)
        assert all(tuple(g["betas"]) == BETAS for g in optim.param_groups)


def test_log_alpha_survives_save_and_restore(trained):
    exp, algo, ckpt = trained
    learned = _log_alpha(algo)
    assert abs(learned - math.log(exp.sac.initial_alpha)) > 1e-3  # the updates moved it
    other = algorithm_config(exp).build_algo()
    try:
        assert _log_alpha(other) == pytest.approx(math.log(exp.sac.initial_alpha))
        other.restore_from_path(str(ckpt))
        assert _log_alpha(other) == pytest.approx(learned, abs=1e-7)
    finally:
        other.stop()


def test_init_from_carries_log_alpha_unless_asked_for_a_fresh_one(trained):
    exp, algo, ckpt = trained
    learned = _log_alpha(algo)
    carried = algorithm_config(exp, init_weights=str(ckpt)).build_algo()
    try:
        assert _log_alpha(carried) == pytest.approx(learned, abs=1e-7)
        # ... and set in place: the alpha optimizer still steps the tensor the loss reads.
        alpha_optim = dict(_learner(carried).get_optimizers_for_module(DEFAULT_MODULE_ID))["alpha"]
        assert alpha_optim.param_groups[0]["params"][0] is _learner(carried).curr_log_alpha[DEFAULT_MODULE_ID]
    finally:
        carried.stop()
    fresh_config = algorithm_config(exp, init_weights=str(ckpt)).training(initial_alpha_from_weights=False)
    fresh = fresh_config.build_algo()
    try:
        assert _log_alpha(fresh) == pytest.approx(math.log(exp.sac.initial_alpha))
    finally:
        fresh.stop()


def test_the_actor_waits_for_actor_starts_days_while_the_critics_learn(ray_session):
    """Critic warm-up: below `actor_starts_days` real days an update moves the critics and not
    the policy; from that day on it moves both."""
    from ray.rllib.utils.metrics import NUM_ENV_STEPS_SAMPLED_LIFETIME

    exp = _experiment()
    exp = exp.model_copy(update={"online": exp.online.model_copy(update={"actor_starts_days": 100})})
    algo = algorithm_config(exp).build_algo()
    try:
        module = _learner(algo).module[DEFAULT_MODULE_ID].unwrapped()

        def weights() -> tuple[list[torch.Tensor], list[torch.Tensor]]:
            actor = [*module.pi_encoder.parameters(), *module.pi.parameters()]
            return [p.detach().clone() for p in actor], [p.detach().clone() for p in module.qf.parameters()]

        def update(days: int) -> None:
            algo.learner_group.update(
                batch=_multi_day_batch(exp, 4 * 32, seed=days), minibatch_size=32, num_epochs=1,
                shuffle_batch_per_epoch=False, timesteps={NUM_ENV_STEPS_SAMPLED_LIFETIME: days},
            )  # fmt: skip

        def moved(before: list[torch.Tensor], after: list[torch.Tensor]) -> bool:
            return any(not torch.equal(a, b) for a, b in zip(before, after, strict=True))

        pi0, q0 = weights()
        update(99)
        pi1, q1 = weights()
        assert moved(q0, q1) and not moved(pi0, pi1)  # the critics learn, the actor waits
        update(100)
        pi2, q2 = weights()
        assert moved(q1, q2) and moved(pi1, pi2)
    finally:
        algo.stop()


def test_the_learners_results_carry_the_td_errors_mean_not_their_series(ray_session):
    """RLlib's SAC loss logs every transition's TD error for a prioritized replay; the suite's is
    uniform, and the series made each iteration's result (and result.json) ten times larger."""
    exp = _experiment()
    algo = algorithm_config(exp).build_algo()
    try:
        results = algo.learner_group.update(
            batch=_multi_day_batch(exp, 4 * 32), minibatch_size=32, num_epochs=1, shuffle_batch_per_epoch=False
        )
    finally:
        algo.stop()
    (learner_results,) = results  # one per learner: the local one
    module = learner_results[DEFAULT_MODULE_ID]
    assert "td_error" not in module
    assert math.isfinite(float(module["td_error_mean"].peek()))
