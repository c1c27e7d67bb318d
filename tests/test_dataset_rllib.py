"""Round trip: a generated dataset, read by RLlib's own offline input, gives back its rows."""

from __future__ import annotations

import numpy as np
import pyarrow.parquet as pq
import pytest

import rllib_office  # noqa: F401  (registers the env with gymnasium, which RLlib falls back to)
from rllib_office.data import schema
from rllib_office.data.generate import generate_dataset
from rllib_office.data.metadata import dataset_spaces, read_metadata, rllib_offline_kwargs
from rllib_office.sim.env import ENV_ID

BATCH = 256


@pytest.fixture(scope="module")
def smoke(ray_session, tmp_path_factory):
    return generate_dataset("smoke", tmp_path_factory.mktemp("rllib") / "smoke", progress=False)


def written(path):
    """The dataset's rows as numpy columns, and a row index keyed by the row's action bytes."""
    meta = read_metadata(path)
    cols: dict[str, list] = {}
    for f in meta["files"]:
        table = pq.read_table(path / f["name"])
        for name in table.column_names:
            values = table.column(name).to_numpy(zero_copy_only=False)
            cols.setdefault(name, []).append(np.stack(values) if values.dtype == object else values)
    cols = {k: np.concatenate(v) for k, v in cols.items()}
    index = {a.tobytes(): i for i, a in enumerate(cols[schema.ACTIONS])}
    assert len(index) == len(cols[schema.ACTIONS])  # random actions: each row is its own key
    return cols, index


def test_our_column_names_are_rllibs():
    from ray.rllib.core.columns import Columns

    assert (schema.OBS, schema.ACTIONS, schema.REWARDS, schema.NEW_OBS) == (
        Columns.OBS,
        Columns.ACTIONS,
        Columns.REWARDS,
        Columns.NEXT_OBS,
    )
    assert (schema.TERMINATEDS, schema.TRUNCATEDS, schema.EPS_ID) == (
        Columns.TERMINATEDS,
        Columns.TRUNCATEDS,
        Columns.EPS_ID,
    )


@pytest.mark.slow  # 20 s measured on 2 cores
def test_rllib_offline_input_yields_the_written_rows(smoke):
    from ray.rllib.algorithms.cql import CQLConfig

    obs_space, act_space = dataset_spaces(smoke)
    config = (
        CQLConfig()
        .environment(ENV_ID, env_config={"scenario": read_metadata(smoke)["source_scenario"]["name"]})
        .env_runners(num_env_runners=0)
        .learners(num_learners=0)
        .training(train_batch_size_per_learner=BATCH, lr=None)
        .offline_data(
            **rllib_offline_kwargs(smoke),
            dataset_num_iters_per_learner=1,
            map_batches_kwargs={"concurrency": 1, "num_cpus": 1},  # 2 CPUs: the default hangs
            materialize_mapped_data=False,
        )
    )
    algo = config.build_algo()
    try:
        env = algo.env_runner.env.unwrapped.envs[0].unwrapped
        assert env.observation_space == obs_space and env.action_space == act_space
        batch = algo.offline_data.sample(num_samples=BATCH, num_shards=0)
    finally:
        algo.stop()
    sampled = next(iter(batch.policy_batches.values()))
    cols, index = written(smoke)
    rows = np.array([index[a.astype(np.float32).tobytes()] for a in sampled[schema.ACTIONS]])
    assert len(rows) == BATCH
    for name in (
        schema.OBS,
        schema.NEW_OBS,
        schema.ACTIONS,
        schema.REWARDS,
        schema.TERMINATEDS,
        schema.TRUNCATEDS,
        schema.VARIANT,
        schema.DAY,
        schema.RESPONSE,
    ):
        np.testing.assert_array_equal(np.asarray(sampled[name]), cols[name][rows], err_msg=name)
    # Extra columns become float32 in RLlib's batch; the written float64 rounds to it.
    np.testing.assert_array_equal(sampled["multiplier"], cols["multiplier"][rows].astype(np.float32))


def test_ray_data_reads_json_lines_as_rllib_asks(ray_session, smoke, tmp_path):
    """RLlib reads with `getattr(ray.data, input_read_method)(input_, **input_read_method_kwargs)`."""
    import ray

    out = generate_dataset("smoke", tmp_path / "json", progress=False, format="json")
    kw = rllib_offline_kwargs(out)
    ds = getattr(ray.data, kw["input_read_method"])(kw["input_"], **kw["input_read_method_kwargs"])
    rows = ds.take_all()
    assert len(rows) == 3000 and set(rows[0]) == set(schema.arrow_schema(["multiplier"]).names)
    cols, index = written(smoke)
    for row in rows[:100]:
        i = index[np.asarray(row[schema.ACTIONS], np.float32).tobytes()]
        assert np.float32(row[schema.REWARDS]) == cols[schema.REWARDS][i]
        assert row[schema.EPS_ID] == cols[schema.EPS_ID][i]
