"""The `sac` behaviour: datasets made of the actions of SAC runs training in each variant."""

from __future__ import annotations

import json

import numpy as np
import pyarrow.parquet as pq
import pytest

from rllib_office.data.generate import generate_dataset
from rllib_office.data.validate import validate_dataset

pytestmark = pytest.mark.slow  # a pretraining on a generated dataset

SMALL = {"transitions": 150, "days_per_variant": 50, "variants_per_shard": 3, "rows_per_file": 150}


def _actions(folder) -> np.ndarray:
    table = pq.read_table(sorted(folder.glob("*.parquet")), columns=["variant", "day", "actions"])
    order = np.lexsort((table.column("day").to_numpy(), table.column("variant").to_numpy()))
    return np.stack(table.column("actions").to_numpy(zero_copy_only=False))[order]


def test_sac_behaviour_dataset_is_valid_and_not_random(ray_session, tmp_path):
    sac = generate_dataset("smoke_sac", tmp_path / "sac", progress=False, **SMALL)
    meta = json.loads((sac / "metadata.json").read_text())
    assert meta["behaviour"]["name"] == "sac"
    report = validate_dataset(sac, sample=0)  # every reward recomputed from the environment
    assert report.rows == SMALL["transitions"]
    rand = generate_dataset("smoke_sac", tmp_path / "random", progress=False, behaviour={"name": "random"}, **SMALL)
    a, b = _actions(sac), _actions(rand)
    assert a.shape == b.shape and np.abs(a).max() <= 1.0
    assert not np.allclose(a, b)
