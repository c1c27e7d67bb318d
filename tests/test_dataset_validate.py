"""`dataset validate` on damaged copies of a good dataset: each fault named, with its file."""

from __future__ import annotations

import json
import shutil

import numpy as np
import pyarrow as pa
import pyarrow.compute as pc
import pyarrow.parquet as pq
import pytest
from typer.testing import CliRunner

from rllib_office.cli import app
from rllib_office.data.config import load_dataset_config
from rllib_office.data.errors import DatasetError
from rllib_office.data.generate import generate_dataset
from rllib_office.data.metadata import content_sha256, read_metadata
from rllib_office.data.schema import ACTIONS, METADATA_FILE, NEW_OBS, REWARDS
from rllib_office.data.validate import validate_dataset
from rllib_office.data.writer import file_sha256, list_column


@pytest.fixture(scope="module")
def good(ray_session, tmp_path_factory):
    return generate_dataset("smoke", tmp_path_factory.mktemp("good") / "smoke", progress=False)


@pytest.fixture
def copy(good, tmp_path):
    """A fresh copy of the good dataset, and the name of its third file."""
    out = tmp_path / "copy"
    shutil.copytree(good, out)
    return out, read_metadata(out)["files"][2]["name"]


def rewrite(folder, name, table):
    """Replace a file and update metadata.json to match: a dataset consistent but wrong inside."""
    pq.write_table(table, folder / name)
    meta = json.loads((folder / METADATA_FILE).read_text())
    for f in meta["files"]:
        if f["name"] == name:
            f["bytes"], f["sha256"] = (folder / name).stat().st_size, file_sha256(folder / name)
    meta["content_sha256"] = content_sha256(meta)
    (folder / METADATA_FILE).write_text(json.dumps(meta))


def set_column(table, name, array):
    field = table.schema.field(name).with_type(array.type)
    return table.set_column(table.schema.get_field_index(name), field, array)


def fails(folder, match, sample=4096):
    with pytest.raises(DatasetError, match=match) as exc:
        validate_dataset(folder, sample=sample)
    assert "\n" not in str(exc.value)
    return str(exc.value)


def test_good_dataset_passes(good):
    assert validate_dataset(good).rows == load_dataset_config("smoke").transitions


def test_flipped_byte(copy):
    folder, name = copy
    data = bytearray((folder / name).read_bytes())
    data[len(data) // 2] ^= 0x01
    (folder / name).write_bytes(bytes(data))
    fails(folder, rf"^{name}: sha256 .* \(the file changed after it was written\)")


def test_truncated_file(copy):
    folder, name = copy
    data = (folder / name).read_bytes()
    (folder / name).write_bytes(data[:-100])
    fails(folder, rf"^{name}: {len(data) - 100} bytes, metadata.json says {len(data)} \(truncated\?\)")


def test_missing_and_stray_files(copy):
    folder, name = copy
    (folder / name).rename(folder / "elsewhere.parquet")
    fails(folder, rf"^{name}: missing \(listed in metadata.json")
    (folder / "elsewhere.parquet").rename(folder / name)
    (folder / "part-99999-000.parquet").write_bytes(b"")
    fails(folder, r"^part-99999-000.parquet: not listed in metadata.json")


def test_missing_metadata(copy):
    folder, _ = copy
    (folder / METADATA_FILE).unlink()
    fails(folder, "metadata.json: missing; not a dataset, or one whose generation did not finish")


def test_edited_metadata(copy):
    folder, _ = copy
    meta = json.loads((folder / METADATA_FILE).read_text())
    meta["variants"][0]["params"]["multiplier"] += 1.0
    (folder / METADATA_FILE).write_text(json.dumps(meta))
    fails(folder, "content_sha256 does not match its contents")


@pytest.mark.parametrize(
    "change, match",
    [
        (
            lambda t: t.rename_columns(["reward" if c == REWARDS else c for c in t.column_names]),
            "missing column\\(s\\) rewards; unexpected column\\(s\\) reward",
        ),
        (lambda t: t.drop_columns(["multiplier"]), "missing column\\(s\\) multiplier"),
        (lambda t: t.append_column("extra", pa.array(np.zeros(t.num_rows))), "unexpected column\\(s\\) extra"),
        (
            lambda t: set_column(t, REWARDS, pc.cast(t.column(REWARDS), pa.float64())),
            "column 'rewards' has type double, expected float",
        ),
    ],
    ids=["renamed", "dropped", "extra", "retyped"],
)
def test_wrong_column(copy, change, match):
    folder, name = copy
    rewrite(folder, name, change(pq.read_table(folder / name)))
    fails(folder, f"^{name}: {match}")


def test_wrong_values(copy):
    folder, name = copy
    table = pq.read_table(folder / name)
    actions = np.stack(table.column(ACTIONS).to_numpy(zero_copy_only=False))
    rewards = table.column(REWARDS).to_numpy().copy()

    bad = actions.copy()
    bad[7, 3] = 1.5
    rewrite(folder, name, set_column(table, ACTIONS, list_column(bad)))
    fails(folder, f"^{name}: row 7: actions outside its space")

    bad[7, 3] = np.nan
    rewrite(folder, name, set_column(table, ACTIONS, list_column(bad)))
    fails(folder, f"^{name}: row 7: actions holds NaN or inf")

    obs = np.stack(table.column(NEW_OBS).to_numpy(zero_copy_only=False))
    rewrite(folder, name, set_column(table, NEW_OBS, list_column(obs[:, :9].copy())))
    fails(folder, f"^{name}: row 0: new_obs has 9 values, expected 10")

    wrong = rewards.copy()
    wrong[11] += 0.01  # a plausible reward, only the simulator knows it is wrong
    rewrite(folder, name, set_column(table, REWARDS, pa.array(wrong)))
    fails(folder, f"^{name}: row 11: rewards differs from the environment's", sample=0)

    rewrite(folder, name, table.slice(0, 100))
    fails(folder, f"^{name}: 100 rows, metadata.json says {table.num_rows}")


def test_duplicate_day(copy):
    folder, name = copy
    table = pq.read_table(folder / name)
    rewrite(folder, name, pa.concat_tables([table.slice(0, 1), table.slice(0, table.num_rows - 1)]))
    fails(folder, f"^{name}: row 0: variant .* day .* appears twice")


def test_cli_exit_codes_and_one_line_errors(copy):
    folder, name = copy
    runner = CliRunner()
    ok = runner.invoke(app, ["dataset", "validate", str(folder)])
    assert ok.exit_code == 0 and ok.output.startswith(f"ok: {folder}: 3,000 rows in 8 files")
    inspect = runner.invoke(app, ["dataset", "inspect", str(folder), "--json"])
    assert inspect.exit_code == 0 and json.loads(inspect.output)["transitions"] == 3000
    (folder / name).unlink()
    bad = runner.invoke(app, ["dataset", "validate", str(folder)])
    assert bad.exit_code == 2
    assert bad.output.strip() == f"rllib-office: error: {name}: missing (listed in metadata.json; 1 missing in all)"
