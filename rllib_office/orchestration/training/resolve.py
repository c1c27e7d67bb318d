"""What a run reads from disk, found once before Ray starts: the step between the experiment
schema (rllib_office.orchestration.config.experiment, which checks values only) and training.

An experiment names its inputs by reference: `init_from` (a run folder or a checkpoint, a path
or a storage URI), `pretrain.dataset`, and, through `init_from`'s experiment.json, the dataset
balanced replay draws from. Resolving looks those run folders up, reads their files and the
datasets' metadata, and fails in one line that names the field (a missing or unfinished run, a
missing or damaged dataset). What it found reaches the trials as values (`RunInputs`, keyed by
the reference), so no trial looks a run folder up again; a trial only copies a URI's checkpoint
or dataset to its node. `run_experiment` resolves before it writes anything or starts Ray;
`run_sweep` before Ray too, and adds the datasets it makes and its pretraining's checkpoints
once they exist.
"""

from __future__ import annotations

import json
from collections.abc import Iterable
from pathlib import Path

from pydantic import BaseModel, ConfigDict

from rllib_office.errors import ConfigError
from rllib_office.orchestration.config.experiment import Experiment

SUMMARY = "summary.json"  # a finished run's scores and the checkpoint it ended at (train.finish_run)
EXPERIMENT_FILE = "experiment.json"  # a run's validated experiment (train.run_experiment)


class ResolvedExperiment(BaseModel):
    """An experiment and what it reads, as found before Ray started: what a trial runs."""

    model_config = ConfigDict(frozen=True)

    experiment: Experiment
    init_checkpoint: str | None = None  # init_from's final checkpoint: a path, or a URI left where it is
    replay_dataset: str | None = None  # balanced replay's dataset (online.offline_fraction > 0): a path or a URI
    dataset_rows: int | None = None  # transitions in pretrain.dataset, as its metadata.json counts them


class RunInputs(BaseModel):
    """What the runs of one command read, by the reference an experiment names it with (a
    sweep's trials share their pretraining and its dataset)."""

    model_config = ConfigDict(frozen=True)

    checkpoints: dict[str, str] = {}  # init_from -> its final checkpoint
    replay_datasets: dict[str, str] = {}  # init_from -> the dataset its pretraining learned from
    dataset_rows: dict[str, int] = {}  # pretrain.dataset -> its transitions

    def adding(self, experiments: Iterable[Experiment], makeable: bool = False) -> RunInputs:
        """These inputs and the ones `experiments` name that are not here yet. `makeable`: a
        missing dataset named by a shipped config is left out (a sweep generates it, then adds it)."""
        checkpoints, replay, rows = dict(self.checkpoints), dict(self.replay_datasets), dict(self.dataset_rows)
        for exp in experiments:
            if exp.pretrain is not None and exp.pretrain.dataset not in rows:
                found = _dataset_rows(exp, makeable)
                if found is not None:
                    rows[exp.pretrain.dataset] = found
            if exp.init_from is not None and exp.init_from not in checkpoints:
                field = f"experiment {exp.name!r}: init_from"
                checkpoints[exp.init_from] = str(final_checkpoint_ref(exp.init_from, field=field))
                _check_same_networks(exp, field)
            if _replays(exp) and exp.init_from not in replay:
                replay[exp.init_from] = replay_dataset(exp)
        return RunInputs(checkpoints=checkpoints, replay_datasets=replay, dataset_rows=rows)

    def of(self, exp: Experiment) -> ResolvedExperiment:
        """`exp` with what it reads (every reference it names was added before Ray started)."""
        try:
            return ResolvedExperiment(
                experiment=exp,
                init_checkpoint=None if exp.init_from is None else self.checkpoints[exp.init_from],
                replay_dataset=self.replay_datasets[exp.init_from] if _replays(exp) else None,
                dataset_rows=None if exp.pretrain is None else self.dataset_rows[exp.pretrain.dataset],
            )
        except KeyError as missing:
            raise RuntimeError(f"experiment {exp.name!r}: {missing} was not resolved before the run") from None


def resolve(exp: Experiment) -> ResolvedExperiment:
    """One experiment with what it reads; a missing or unfinished run, a missing or damaged
    dataset fails here in one line (ConfigError)."""
    return RunInputs().adding([exp]).of(exp)


def _replays(exp: Experiment) -> bool:
    """Whether balanced replay draws from the pretraining's dataset."""
    return exp.online is not None and exp.online.offline_fraction > 0 and exp.init_from is not None


def _dataset_rows(exp: Experiment, makeable: bool) -> int | None:
    """pretrain.dataset's transitions, once every file its metadata lists is there; None when it
    is missing, `makeable` and named by a shipped config."""
    from rllib_office.data.locate import check_readable, dataset_location, dataset_name, has_dataset

    p = exp.pretrain
    path = dataset_location(p.dataset)
    name = dataset_name(p.dataset)
    if has_dataset(path):
        try:
            meta = check_readable(path)  # a dataset this code can read, its files all there
        except ConfigError as exc:
            raise ConfigError(f"experiment {exp.name!r}: pretrain.dataset: {exc}") from None
        return sum(f["rows"] for f in meta["files"])
    if makeable and name is not None:
        return None
    make = f"rllib-office dataset generate {name or f'NAME --out {p.dataset}'}"
    raise ConfigError(
        f"experiment {exp.name!r}: pretrain.dataset: {str(path)!r} holds no dataset; make it with `{make}`"
    )


def _check_same_networks(exp: Experiment, field: str) -> None:
    """The `init_from` run learned the networks this experiment's algorithm learns (its
    experiment.json's `algorithm`; a run without one, or without the file, is SAC's)."""
    from rllib_office.rl.algorithm_registry import traits

    saved = _run_file_above(exp.init_from, EXPERIMENT_FILE)
    try:
        trained = json.loads(saved.read_text()).get("algorithm", "sac") if saved is not None else "sac"
        theirs, ours = traits(trained).networks, traits(exp.algorithm).networks
    except (OSError, ValueError) as exc:
        raise ConfigError(f"{field}: {exc}") from None
    if theirs != ours:
        raise ConfigError(
            f"{field}: that run trained algorithm {trained!r}, whose weights do not load into {exp.algorithm!r}'s "
            f"networks; start {exp.algorithm!r} from a run of an algorithm with its networks"
        )


def trained_networks(exp: Experiment, field: str) -> tuple[list[int], str]:
    """The hidden sizes and activation of the policy the `init_from` run trained (its
    experiment.json's `sac`, in or above the checkpoint or bundle): what a `screened_policy`
    builds its module with."""
    saved = _run_file_above(exp.init_from, EXPERIMENT_FILE)
    if saved is None:
        raise ConfigError(f"{field}: no {EXPERIMENT_FILE} in or above {exp.init_from!r}: its networks are unknown")
    try:
        sac = json.loads(saved.read_text())["sac"]
        return [int(h) for h in sac["hidden"]], str(sac["activation"])
    except (OSError, ValueError, KeyError, TypeError):
        raise ConfigError(f"{field}: {str(saved)!r} names no SAC networks (sac.hidden, sac.activation)") from None


def replay_dataset(exp: Experiment) -> str:
    """The dataset whose transitions fill `online.offline_fraction` of each update's batch: the
    one the `init_from` pretraining learned from (its experiment.json says which), checked
    readable; an absolute path, or a URI left where it is."""
    from rllib_office.data.locate import check_readable, dataset_location, dataset_name, has_dataset
    from rllib_office.storage import is_uri

    where = f"experiment {exp.name!r}: online.offline_fraction"
    saved = _run_file_above(exp.init_from, EXPERIMENT_FILE)  # a sweep's trial gets a checkpoint inside the run
    if saved is None:
        above = f"in or above init_from {exp.init_from!r}"
        raise ConfigError(f"{where}: no {EXPERIMENT_FILE} {above}: no dataset to replay")
    try:
        dataset = json.loads(saved.read_text())["pretrain"]["dataset"]
    except (OSError, ValueError, KeyError, TypeError):
        raise ConfigError(f"{where}: {str(saved)!r} names no pretraining dataset to replay") from None
    if not Path(dataset).is_absolute() and dataset_name(dataset) is None and not is_uri(dataset):
        # A run made before datasets were stored absolute: against the folders above its run
        # folder, one of which it ran from.
        base = next((d for d in saved.parents if has_dataset(d / dataset)), None)
        dataset = str(base / dataset) if base else dataset
    path = dataset_location(dataset)
    try:
        check_readable(path)
    except ConfigError as exc:
        raise ConfigError(f"{where}: the pretraining's dataset: {exc}") from None
    return dataset if is_uri(dataset) else str(path)


def _run_file_above(ref: str, name: str) -> Path | None:
    """`name` in the run folder `ref` or the nearest folder above it (a path or a storage URI),
    as a local file; None if none has it."""
    from rllib_office.storage import exists, is_uri, local_copy, parent_ref

    if not is_uri(ref):
        start = Path(ref).expanduser().resolve()
        return next((d / name for d in (start, *start.parents) if (d / name).exists()), None)
    while ref.count("/") > 2:  # scheme://bucket/... down to the bucket
        if exists(f"{ref}/{name}"):
            return local_copy(f"{ref}/{name}")
        ref = parent_ref(ref)
    return None


def final_checkpoint(run: str | Path, field: str = "run") -> Path:
    """The last checkpoint of a finished run folder on this machine: `final_checkpoint_ref`'s,
    copied here first when it is a storage URI."""
    return local_checkpoint(final_checkpoint_ref(run, field))


def _make_it(run_dir: Path) -> str:
    """The command that makes a missing run, where its folder is named for a shipped experiment
    (`results/pretrain_sac` <- `pretrain_sac.yaml`), else the plain advice."""
    from rllib_office.paths import EXPERIMENT_DIR

    if not (EXPERIMENT_DIR / f"{run_dir.name}.yaml").exists():
        return "train it first"
    try:
        out = run_dir.relative_to(Path.cwd())
    except ValueError:
        out = run_dir
    return f"make it with `rllib-office train {run_dir.name} --out {out}`"


def local_checkpoint(ref: str | Path) -> Path:
    """A checkpoint found by `final_checkpoint_ref` on this machine: a path as it is, a URI
    copied to this node first (rllib_office.storage.local_copy), as a trial loads it."""
    from rllib_office.storage import is_uri, local_copy

    return local_copy(ref) if is_uri(str(ref)) else Path(ref)


def final_checkpoint_ref(run: str | Path, field: str = "run") -> str | Path:
    """Where the last checkpoint of a finished run folder is (named in its summary.json), or `run`
    itself when it is an algorithm checkpoint (the pretraining ablation picks one of several) or a
    pretrained bundle (rllib_office.pretrained.bundle):
    an absolute path, or a URI left where it is (checked to exist, never downloaded), so a
    caller that only validates, or hands the reference to a trial, copies nothing."""
    from rllib_office.storage import exists, is_uri, local_copy

    ref = str(run)
    if is_uri(ref):
        if exists(f"{ref}/rllib_checkpoint.json"):
            return ref
        if not exists(f"{ref}/{SUMMARY}"):
            raise ConfigError(f"{field}: {ref!r} is not a finished run (no {SUMMARY}); train it first")
        named = json.loads(local_copy(f"{ref}/{SUMMARY}").read_text())["checkpoint"]
        if not exists(named):
            raise ConfigError(f"{field}: checkpoint {named!r} named in {ref}/{SUMMARY} does not exist")
        return named
    from rllib_office.pretrained.bundle import is_bundle, verify_bundle

    run_dir = Path(ref).expanduser().resolve()  # Ray's checkpoint reader takes absolute paths only
    if is_bundle(run_dir):
        try:
            verify_bundle(run_dir)  # a damaged file fails here, before Ray starts
        except ConfigError as exc:
            raise ConfigError(f"{field}: {exc}") from None
        return run_dir
    if (run_dir / "rllib_checkpoint.json").exists():
        return run_dir
    summary = run_dir / SUMMARY
    if not summary.exists():
        raise ConfigError(f"{field}: {str(run_dir)!r} is not a finished run (no {SUMMARY}); {_make_it(run_dir)}")
    named = json.loads(summary.read_text())["checkpoint"]
    if is_uri(named):  # a run trained into a URI and pulled here: its checkpoint stays there
        return final_checkpoint_ref(named, field)
    ckpt = Path(named)
    if not ckpt.exists():
        raise ConfigError(f"{field}: checkpoint {str(ckpt)!r} named in {summary} does not exist")
    return ckpt
