"""The transition replay buffer: the ring's wrap-around, uniform sampling, its state's round trip."""

from __future__ import annotations

import numpy as np
import pytest
from ray.rllib.core.columns import Columns
from scipy import stats

from rllib_office.rl.replay import TransitionReplayBuffer


def _rows(start: int, n: int) -> dict[str, np.ndarray]:
    """n transitions numbered start.. (every column carries the number, so a row is traceable)."""
    k = np.arange(start, start + n, dtype=np.float32)
    return {
        Columns.OBS: np.stack([k, -k], axis=1),
        Columns.ACTIONS: np.tile(k[:, None], (1, 10)),
        Columns.REWARDS: k,
        Columns.NEXT_OBS: np.stack([k + 0.5, -k], axis=1),
        Columns.TERMINATEDS: (k.astype(int) % 2).astype(bool),
    }


def _numbers(columns: dict[str, np.ndarray]) -> list[int]:
    """The row numbers in columns, after checking every column tells the same number."""
    k = columns[Columns.REWARDS]
    np.testing.assert_array_equal(columns[Columns.OBS], np.stack([k, -k], axis=1))
    np.testing.assert_array_equal(columns[Columns.ACTIONS], np.tile(k[:, None], (1, 10)))
    np.testing.assert_array_equal(columns[Columns.NEXT_OBS][:, 0], k + 0.5)
    np.testing.assert_array_equal(columns[Columns.TERMINATEDS], k.astype(int) % 2 == 1)
    return k.astype(int).tolist()


def test_wrap_around_keeps_the_newest_rows_oldest_first():
    buf = TransitionReplayBuffer(capacity=7)
    buf.add(_rows(0, 5))
    assert len(buf) == 5 and _numbers(buf.in_order()) == [0, 1, 2, 3, 4]
    buf.add(_rows(5, 4))  # 9 rows into 7 slots: 0 and 1 make way
    assert len(buf) == 7 and _numbers(buf.in_order()) == [2, 3, 4, 5, 6, 7, 8]
    buf.add(_rows(9, 3))
    assert _numbers(buf.in_order()) == [5, 6, 7, 8, 9, 10, 11]
    buf.add(_rows(12, 20))  # more rows than the capacity in one add: only the newest 7 stay
    assert len(buf) == 7 and _numbers(buf.in_order()) == list(range(25, 32))
    assert set(_numbers(buf.sample(500))) == set(range(25, 32))  # only stored rows are drawn


def test_sampling_is_uniform_over_the_stored_rows():
    """A chi-square test on 40,000 draws over 50 rows; the rows were added in several adds and
    wrapped, so a sampler biased to recent, old or first-added rows fails it."""
    buf = TransitionReplayBuffer(capacity=50, seed=3)
    for start in range(0, 80, 16):
        buf.add(_rows(start, 16))  # 80 rows: the ring wrapped, rows 30..79 stored
    counts = np.bincount(np.array(_numbers(buf.sample(40_000))) - 30, minlength=50)
    assert len(counts) == 50 and counts.min() > 0
    assert stats.chisquare(counts).pvalue > 1e-4
    # The test's own power: a sampler with a mild bias to the newest half fails it.
    rng = np.random.default_rng(0)
    biased = np.where(rng.random(40_000) < 0.55, rng.integers(25, 50, 40_000), rng.integers(0, 25, 40_000))
    assert stats.chisquare(np.bincount(biased, minlength=50)).pvalue < 1e-4


def test_state_round_trip_gives_the_same_rows_ring_position_and_draws():
    buf = TransitionReplayBuffer(capacity=10, seed=5)
    buf.add(_rows(0, 6))
    buf.add(_rows(6, 7))  # wrapped: rows 3..12 stored, the next write goes to slot 3 (mid-ring)
    assert buf.get_state()["next"] == 3
    buf.sample(7)  # the rng has moved on
    state = buf.get_state()
    copy = TransitionReplayBuffer(capacity=10, seed=99)
    copy.set_state(state)
    assert len(copy) == len(buf) and _numbers(copy.in_order()) == _numbers(buf.in_order()) == list(range(3, 13))
    assert _numbers(copy.sample(20)) == _numbers(buf.sample(20))  # the same rng state: the same draws
    buf.add(_rows(13, 4))  # ... and the next rows land in the same slots
    copy.add(_rows(13, 4))
    assert _numbers(copy.in_order()) == _numbers(buf.in_order()) == list(range(7, 17))


def test_empty_buffer_refuses_to_sample():
    with pytest.raises(ValueError, match="empty"):
        TransitionReplayBuffer(capacity=4).sample(1)


def test_blended_sample_gives_every_minibatch_its_share_of_offline_rows_whole():
    from rllib_office.rl.replay import blended_sample

    real, offline = TransitionReplayBuffer(100, seed=0), TransitionReplayBuffer(100, seed=1)
    real.add(_rows(0, 50))
    offline.add(_rows(1000, 80))  # numbered from 1000: a row tells which buffer it came from
    for fraction, batch in ((0.5, 8), (0.25, 256), (0.1, 7)):
        out = blended_sample(real, offline, 4, batch, fraction)
        numbers = np.array(_numbers(out))  # every column of a row still tells the same number
        assert len(numbers) == 4 * batch
        from_offline = (numbers >= 1000).reshape(4, batch).sum(axis=1)
        assert (from_offline == round(fraction * batch)).all(), (fraction, from_offline)
    assert max(_numbers(blended_sample(real, offline, 2, 16, 0.0))) < 1000


class _CountingBuffer(TransitionReplayBuffer):
    """A buffer that counts the rows it was given (the class the config names)."""

    added = 0

    def add(self, columns: dict[str, np.ndarray]) -> None:
        _CountingBuffer.added += len(columns[Columns.REWARDS])
        super().add(columns)


def test_the_buffer_class_the_config_names_is_the_one_the_real_days_go_into(ray_session):
    from rllib_office.orchestration.config.experiment import load_experiment
    from rllib_office.orchestration.training.algo_config import algorithm_config

    cfg = algorithm_config(load_experiment("online_sac_smoke")).training(transition_buffer_class=_CountingBuffer)
    algo = cfg.build_algo()
    try:
        algo.train()
        assert type(algo.local_replay_buffer) is _CountingBuffer and _CountingBuffer.added == len(algo.day_log) > 0
        assert len(algo.local_replay_buffer) == len(algo.day_log)
    finally:
        algo.stop()


def test_a_replay_buffer_type_that_would_be_ignored_is_refused():
    """(An API user's config: the YAML has no such field, so RLlib's own error form is kept.)"""
    from rllib_office.orchestration.config.experiment import load_experiment
    from rllib_office.orchestration.training.algo_config import algorithm_config

    cfg = algorithm_config(load_experiment("online_sac_smoke"))
    cfg.training(replay_buffer_config={"type": "PrioritizedEpisodeReplayBuffer", "capacity": 1000})
    with pytest.raises(ValueError, match="would not be used"):
        cfg.validate()
    with pytest.raises(ValueError, match="transition_buffer_class"):
        algorithm_config(load_experiment("online_sac_smoke")).training(transition_buffer_class=dict).validate()
