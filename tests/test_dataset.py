"""Offline datasets: configs, generation, determinism, crash safety, and validate's verdicts."""

from __future__ import annotations

import json
import shutil
import sys

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest
from typer.testing import CliRunner

from rllib_office.cli import app
from rllib_office.data.behaviour import register_behaviour
from rllib_office.data.config import load_dataset_config
from rllib_office.data.generate import generate_dataset
from rllib_office.data.metadata import read_metadata
from rllib_office.data.schema import ACTIONS, DAY, RESPONSE, REWARDS, VARIANT, arrow_schema
from rllib_office.data.summary import dataset_summary
from rllib_office.data.validate import validate_dataset
from rllib_office.errors import ConfigError

SMOKE = load_dataset_config("smoke")


@pytest.fixture(scope="module")
def smoke(ray_session, tmp_path_factory):
    return generate_dataset(SMOKE, tmp_path_factory.mktemp("data") / "smoke", progress=False)


def read_all(path):
    meta = read_metadata(path)
    return pa.concat_tables(pq.read_table(path / f["name"]) for f in meta["files"])


# -- configs -------------------------------------------------------------------------------------
def test_paper_config_is_the_papers_dataset():
    paper = load_dataset_config("paper")
    assert paper.transitions == 768_000
    assert paper.counts_per_response() == dict.fromkeys(
        ("linear_2021", "sinusoidal_2021", "threshold_exp_2021"), 256_000
    )
    assert paper.source_scenario().name == "officelearn-2021"
    assert (paper.randomize["multiplier"].low, paper.randomize["multiplier"].high) == (5.0, 15.0)
    assert paper.behaviour.name == "random" and paper.format == "parquet"


def test_shares_round_to_the_exact_total():
    cfg = load_dataset_config(SMOKE, transitions=1001, responses={"linear_2021": 1, "sinusoidal_2021": 2})
    assert cfg.counts_per_response() == {"linear_2021": 334, "sinusoidal_2021": 667}


@pytest.mark.parametrize(
    "overrides, message",
    [
        ({"behaviour": "nope"}, "unknown behaviour 'nope'"),
        ({"behaviour": "nope"}, "unknown behaviour 'nope'; available: random"),
        ({"behaviour": {"name": "random", "options": {"x": 1}}}, "takes no options"),
        ({"rows_per_file": 0}, "rows_per_file"),
        ({"responses": {"linear_2021": -1}}, "shares must be finite and > 0"),
        ({"responses": {"linear": 1, "curtail_shift_2021": 1}}, "has no multiplier"),
        ({"randomize": {"people": {"low": 1, "high": 2}}}, "randomize.people: not a float scenario parameter"),
        ({"scenario": "nope"}, "unknown scenario 'nope'"),
    ],
)
def test_config_mistakes_are_one_line(overrides, message):
    with pytest.raises(ConfigError, match=message) as exc:
        load_dataset_config(SMOKE, **overrides)
    assert "\n" not in str(exc.value)


def test_outcome_dependent_observations_are_refused(tmp_path):
    scenario = tmp_path / "s.yaml"
    text = (load_dataset_config("smoke").source_scenario().model_dump(mode="json")) | {
        "observation": ["price", "prev_demand"]
    }
    scenario.write_text(json.dumps(text))  # JSON is YAML
    with pytest.raises(ConfigError, match="observes prev_demand"):
        load_dataset_config(SMOKE, scenario=str(scenario))


# -- generation ----------------------------------------------------------------------------------
def test_smoke_dataset_is_what_the_config_asks(smoke):
    meta = read_metadata(smoke)
    table = read_all(smoke)
    assert table.schema.equals(arrow_schema(["multiplier"]))
    assert table.num_rows == meta["counts"]["transitions"] == SMOKE.transitions
    assert max(f["rows"] for f in meta["files"]) <= SMOKE.rows_per_file
    assert meta["counts"]["per_response"]["linear_2021"] == {"transitions": 1000, "variants": 10}
    assert len(meta["variants"]) == 30 and meta["behaviour"] == {"name": "random", "options": {}}
    multipliers = np.array([v["params"]["multiplier"] for v in meta["variants"]])
    assert ((multipliers >= 5) & (multipliers <= 15)).all() and np.unique(multipliers).size == 30
    actions = np.stack(table.column(ACTIONS).to_numpy(zero_copy_only=False))
    assert actions.dtype == np.float32 and actions.min() >= -1 and actions.max() <= 1
    assert abs(actions.mean()) < 0.05 and actions.std() > 0.5  # uniform over [-1, 1]
    first = pq.read_table(smoke / meta["files"][0]["name"])  # shard 0: variants 0, 4, ..., 28
    assert set(first.column(VARIANT).to_numpy()) == set(range(0, 30, 4))
    assert set(first.column(RESPONSE).to_numpy()) == {0, 1, 2}  # every file mixes the responses
    assert meta["observation_space"]["shape"] == [10] and meta["action_space"]["low"] == [-1.0] * 10
    assert meta["git_commit"] and meta["package_version"] and meta["created_at"]


def test_validate_passes_and_recomputes_every_row(smoke):
    report = validate_dataset(smoke, sample=0)
    assert report.rows == report.recomputed_rows == SMOKE.transitions


def test_inspect_counts_and_rewards_per_response(smoke):
    s = dataset_summary(smoke)
    assert {r: e["transitions"] for r, e in s["per_response"].items()} == SMOKE.counts_per_response()
    rewards = read_all(smoke).column(REWARDS).to_numpy()
    lin = s["per_response"]["linear_2021"]["reward"]
    assert rewards.min() <= lin["min"] <= lin["mean"] <= lin["max"] <= rewards.max()


def test_same_seed_same_content_other_seed_other_content(smoke, tmp_path):
    again = generate_dataset(SMOKE, tmp_path / "again", progress=False)
    other = generate_dataset(SMOKE, tmp_path / "other", progress=False, seed=1)
    first, second, third = (read_metadata(p) for p in (smoke, again, other))
    assert first["created_at"] and first["content_sha256"] == second["content_sha256"]
    assert [f["sha256"] for f in first["files"]] == [f["sha256"] for f in second["files"]]
    assert third["content_sha256"] != first["content_sha256"]
    a, b = (np.stack(read_all(p).column(ACTIONS).to_numpy(zero_copy_only=False)) for p in (smoke, other))
    assert not np.array_equal(a, b)


def test_rows_do_not_depend_on_the_shard_layout(smoke, tmp_path):
    """Seeds are per variant: other shards (other tasks, other files) hold the same days."""
    other = generate_dataset(SMOKE, tmp_path / "other", progress=False, variants_per_shard=3, rows_per_file=999)

    def by_day(path):
        t = read_all(path)
        return t.take(np.lexsort((t.column(DAY).to_numpy(), t.column(VARIANT).to_numpy())))

    assert len(read_metadata(other)["files"]) != len(read_metadata(smoke)["files"])
    assert by_day(other).equals(by_day(smoke))


def test_existing_dataset_is_kept_unless_overwrite(smoke, tmp_path):
    out = tmp_path / "d"
    shutil.copytree(smoke, out)
    with pytest.raises(ConfigError, match="already exists there; pass --overwrite"):
        generate_dataset(SMOKE, out, progress=False)
    generate_dataset(SMOKE, out, progress=False, overwrite=True, seed=3)
    assert read_metadata(out)["seeds"]["seed"] == 3
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "notes.txt").write_text("not a dataset")
    with pytest.raises(ConfigError, match="exists and is not a dataset"):
        generate_dataset(SMOKE, tmp_path / "mine", progress=False, overwrite=True)


def failing_behaviour(ctx):
    """Fails on variant 20 (in shard 0 of 4), while other shards write their files."""
    if ctx.variant == 20:
        raise RuntimeError("behaviour crashed")
    return np.zeros((ctx.days, 10), np.float32)


def interrupt(_result):
    raise KeyboardInterrupt


@pytest.fixture
def by_value():
    """Ray workers cannot import tests/: ship this module's behaviours by value."""
    import ray.cloudpickle

    ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
    yield
    ray.cloudpickle.unregister_pickle_by_value(sys.modules[__name__])


def test_a_crash_or_ctrl_c_leaves_no_dataset_and_keeps_the_old_one(ray_session, by_value, smoke, tmp_path):
    register_behaviour("test_failing", failing_behaviour, replace=True)
    with pytest.raises(Exception, match="behaviour crashed"):
        generate_dataset(SMOKE, tmp_path / "new", progress=False, behaviour="test_failing")
    out = tmp_path / "kept"
    shutil.copytree(smoke, out)
    with pytest.raises(KeyboardInterrupt):
        generate_dataset(SMOKE, out, progress=False, overwrite=True, seed=5, on_result=interrupt)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["kept"]  # no partial or hidden folder
    assert read_metadata(out)["seeds"]["seed"] == SMOKE.seed
    validate_dataset(out)


def test_a_registered_behaviour_chooses_the_actions(ray_session, by_value, tmp_path):
    register_behaviour("test_constant", constant_behaviour, replace=True)
    out = generate_dataset(SMOKE, tmp_path / "c", progress=False, behaviour="test_constant", transitions=300)
    actions = np.stack(read_all(out).column(ACTIONS).to_numpy(zero_copy_only=False))
    assert (actions == np.float32(0.25)).all()
    validate_dataset(out, sample=0)
    register_behaviour("test_bad_shape", lambda ctx: np.zeros((ctx.days, 3)), replace=True)
    with pytest.raises(ConfigError, match="behaviour 'test_bad_shape': returned actions of shape"):
        generate_dataset(SMOKE, tmp_path / "bad", progress=False, behaviour="test_bad_shape", transitions=30)


def constant_behaviour(ctx):
    return np.full((ctx.days, 10), 0.25, np.float32)


def test_json_lines_hold_the_same_rows(smoke, tmp_path):
    out = generate_dataset(SMOKE, tmp_path / "j", progress=False, format="json")
    validate_dataset(out, sample=100)
    meta = read_metadata(out)
    assert all(f["name"].endswith(".jsonl") for f in meta["files"]) and meta["rllib"]["input_read_method"] == (
        "read_json"
    )
    first = json.loads((out / meta["files"][0]["name"]).open().readline())
    row = pq.read_table(smoke / read_metadata(smoke)["files"][0]["name"]).slice(0, 1).to_pylist()[0]
    assert first == row


def test_cli_generate_publishes_once(ray_session, tmp_path):
    runner = CliRunner()
    args = ["dataset", "generate", "smoke", "--out", str(tmp_path / "d"), "--seed", "2"]
    first = runner.invoke(app, args)
    assert first.exit_code == 0, first.output
    assert first.output.strip().endswith(f"wrote {tmp_path / 'd'}")
    assert read_metadata(tmp_path / "d")["seeds"]["seed"] == 2
    again = runner.invoke(app, args)
    assert again.exit_code == 2
    assert "already exists there; pass --overwrite" in again.output
