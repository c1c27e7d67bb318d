"""The `rllib-office` command: one short function per subcommand, each calling library code.

A user's mistake (bad config, bad dataset, bad field) is one line on stderr and exit code 2;
anything else is a bug and keeps its traceback.
"""

from __future__ import annotations

import functools
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

import typer
import typer.core

from rllib_office.errors import ConfigError, RunIncomplete

DESCRIPTION = (
    "Reinforcement learning for an office's energy prices (Offline-Online SAC, DAgger SAC) on Ray "
    "RLlib: simulate the office, make offline datasets, train and sweep controllers, report "
    "their cost against TOU pricing. Start with `rllib-office quickstart`."
)


def _flags_without_type(display: Callable[..., Any]) -> Callable[..., Any]:
    """Typer 0.29 prints `--resume <bool>` for a flag, which reads as if it took a value."""

    @functools.wraps(display)
    def wrapper(self: Any, ctx: Any) -> Any:
        return None if getattr(self, "is_flag", False) else display(self, ctx)

    return wrapper


typer.core.TyperOption.display_type_rich = _flags_without_type(typer.core.TyperOption.display_type_rich)
app = typer.Typer(add_completion=False, no_args_is_help=True, help=DESCRIPTION)
bench_app = typer.Typer(no_args_is_help=True, help="Benchmarks that print figures (never timed tests).")
app.add_typer(bench_app, name="bench")


def user_errors(fn: Callable[..., Any]) -> Callable[..., Any]:
    """Turn a ConfigError into one line on stderr and exit code 2."""

    @functools.wraps(fn)
    def wrapper(*args: Any, **kwargs: Any) -> Any:
        try:
            return fn(*args, **kwargs)
        except ConfigError as exc:
            typer.echo(f"rllib-office: error: {exc}", err=True)
            raise typer.Exit(2) from None
        except RunIncomplete as exc:
            typer.echo(f"rllib-office: incomplete: {exc}", err=True)
            raise typer.Exit(1) from None

    return wrapper


def checked_cpus(num_cpus: int | None) -> int | None:
    """`--num-cpus`, checked before Ray starts (Ray itself fails deep inside on 0 or less)."""
    if num_cpus is not None and num_cpus < 1:
        raise ConfigError(f"--num-cpus: a number of CPUs >= 1, or leave it out for all (got {num_cpus})")
    return num_cpus


@app.command()
@user_errors
def baselines(
    scenario: list[str] = typer.Option(
        ["officelearn-2021", "paper"],
        "--scenario",
        "-s",
        help="Scenario name or YAML path (repeat for several; default: the learning office, then the paper's).",
    ),
    as_json: bool = typer.Option(False, "--json", help="Print a JSON object instead of a table."),
) -> None:
    """TOU, Flat and Oracle: $/day, $/yr (Social Game included), kWh/day, kg CO2/yr."""
    from rllib_office.orchestration.report.terminal import baselines_table
    from rllib_office.sim.baselines import all_baselines
    from rllib_office.sim.scenario import load_scenario

    scenarios = [load_scenario(name) for name in scenario]
    results = {s.name: (s, all_baselines(s)) for s in scenarios}
    if as_json:
        out = {n: {k: v.as_dict() for k, v in r.items()} for n, (_, r) in results.items()}
        typer.echo(json.dumps(out[scenarios[0].name] if len(scenarios) == 1 else out, indent=2))
        return
    for s, r in results.values():
        typer.echo(baselines_table(s, r))


@app.command()
@user_errors
def quickstart(
    out: Path = typer.Option(
        Path("results/quickstart"),
        "--out",
        "-o",
        help="The sweep (OUT/sweep: its trials) and its report (OUT/sweep/report: results.md, "
        "cost_vs_real_days.png, policy_vs_real_days.png, cost_first_1000_days.png).",
    ),
    num_cpus: int | None = typer.Option(None, help="CPUs for the embedded Ray (default: all)."),
    pretrain: bool = typer.Option(
        False,
        "--pretrain",
        help="Make the shipped pretraining again first: the 768,000-day `paper` dataset (offline_data/paper), "
        "pretrain_sac into OUT/pretrain_sac (about 15 min on 2 idle cores), its bundle over "
        "rllib_office/pretrained/pretrain_sac.",
    ),
) -> None:
    """The main job: baselines, the paper's pretraining (shipped, sha256-checked), then Online
    SAC, Offline-Online SAC fine-tuned from it and Optuna's GP, 3 seeds x 2,000 real days
    (tune_configs/sweeps/quickstart.yaml), and the report in OUT/sweep/report: its figures, and
    results.md with the paper's claims beside this run's seeds. A rerun keeps what is done."""
    from rllib_office.orchestration.quickstart import run_quickstart

    run_quickstart(out, checked_cpus(num_cpus), pretrain=pretrain)


# -- dataset commands (rllib_office.data) ---------------------------------------------------------
dataset_app = typer.Typer(no_args_is_help=True, help="Offline datasets of simulated days: make, inspect, check.")
app.add_typer(dataset_app, name="dataset")


@dataset_app.command("generate")
@user_errors
def dataset_generate(
    config: str = typer.Argument(..., help="Dataset config: a name in tune_configs/datasets/ or a YAML path."),
    out: str | None = typer.Option(
        None, "--out", "-o", help="The dataset folder or storage URI to create (default for a NAME: offline_data/NAME)."
    ),
    overwrite: bool = typer.Option(False, "--overwrite", help="Replace a dataset already at --out."),
    seed: int | None = typer.Option(None, "--seed", help="Override the config's seed."),
    num_cpus: int | None = typer.Option(None, "--num-cpus", help="CPUs for Ray (default: all)."),
) -> None:
    """Simulate the config's days as Ray tasks and publish the dataset at --out when complete."""
    from rllib_office.data.config import load_dataset_config
    from rllib_office.data.generate import generate_dataset
    from rllib_office.data.locate import dataset_location, dataset_name
    from rllib_office.storage import is_uri

    if out is None and dataset_name(config) is None:
        if not config.endswith((".yaml", ".yml")):
            load_dataset_config(config)  # an unknown name: one line naming the close or all shipped ones
        raise ConfigError(f"--out: needed for {config!r}, which is not a shipped dataset config's name")
    out = out or str(dataset_location(config))
    overrides = {} if seed is None else {"seed": seed}
    path = generate_dataset(config, out, overwrite=overwrite, num_cpus=checked_cpus(num_cpus), **overrides)
    typer.echo(f"wrote {out if is_uri(out) else path}")


@dataset_app.command("inspect")
@user_errors
def dataset_inspect(
    path: str = typer.Argument(..., help="A dataset folder."),
    as_json: bool = typer.Option(False, "--json", help="Print a JSON object instead of a table."),
) -> None:
    """Counts, spaces, provenance, and reward statistics per response type."""
    from rllib_office.data.summary import dataset_summary, summary_text

    summary = dataset_summary(path)
    typer.echo(json.dumps(summary, indent=2) if as_json else summary_text(summary), nl=as_json)


@dataset_app.command("validate")
@user_errors
def dataset_validate(
    path: str = typer.Argument(..., help="A dataset folder."),
    sample: int | None = typer.Option(
        None, "--sample", min=0, help="Rows whose transitions are recomputed (0: all; default: a few thousand)."
    ),
) -> None:
    """Schema, spaces, NaN/inf, checksums, files, counts; recomputes a sample of rows' rewards."""
    from rllib_office.data.validate import validate_dataset

    r = validate_dataset(path) if sample is None else validate_dataset(path, sample=sample)
    typer.echo(
        f"ok: {r.path}: {r.rows:,} rows in {r.files} files; {r.recomputed_rows:,} rows recomputed "
        f"from the environment; content sha256 {r.content_sha256}"
    )


# -- training commands (rllib_office.rl) ----------------------------------------------------------
@app.command()
@user_errors
def train(
    config: str = typer.Argument(..., help="An experiment: a name in tune_configs/experiments/ or a YAML path."),
    out: str = typer.Option(
        ..., "--out", "-o", help="Run folder or storage URI (s3://...); an interrupted run there resumes."
    ),
    set_: list[str] = typer.Option([], "--set", help="Override a field: --set online.real_days=400"),
    num_cpus: int | None = typer.Option(None, help="CPUs for the embedded Ray (default: all)."),
    tensorboard: bool = typer.Option(False, "--tensorboard", help="Also write TensorBoard event files (slower)."),
) -> None:
    """Run one experiment (a Ray Tune run of one trial) and write its tables and summary."""
    from rllib_office.config_files import parse_sets
    from rllib_office.orchestration.config.experiment import load_experiment
    from rllib_office.orchestration.report.terminal import run_summary_text
    from rllib_office.orchestration.training.train import run_experiment

    num_cpus = checked_cpus(num_cpus)
    exp = load_experiment(config, parse_sets(set_))
    summary = run_experiment(exp, out, num_cpus=num_cpus, tensorboard=tensorboard)
    typer.echo(run_summary_text(summary, out))


@bench_app.command("learner")
@user_errors
def bench_learner_cmd(
    seconds: float = typer.Option(20.0, min=1.0, help="Timed seconds per measurement."),
    dataset: str | None = typer.Option(None, help="Dataset folder for the offline rate (default: a smoke one)."),
    rounds: int = typer.Option(4, min=1, help="Rounds the seconds are split into, the three interleaved."),
    threads: int | None = typer.Option(None, min=1, help="torch threads of all three (default: a Tune trial's)."),
    as_json: bool = typer.Option(False, "--json"),
) -> None:
    """RLlib SAC updates/s (online and offline) against a plain-torch SAC update, same networks."""
    from rllib_office.orchestration.bench.learner import bench_learner

    r = bench_learner(seconds, dataset, rounds, threads)
    if as_json:
        typer.echo(json.dumps(r.as_dict()))
        return
    typer.echo(f"batch {r.batch_size}, torch threads {r.torch_threads}")
    typer.echo(f"RLlib SAC online  {r.rllib_updates_per_s:7.1f} updates/s  ratio {r.ratio:.2f}")
    typer.echo(f"RLlib SAC offline {r.rllib_offline_updates_per_s:7.1f} updates/s  ratio {r.offline_ratio:.2f}")
    typer.echo(f"plain torch SAC   {r.torch_updates_per_s:7.1f} updates/s")


@bench_app.command("protocol")
@user_errors
def bench_protocol_cmd(
    real_days: int = typer.Option(1000, min=300, help="Real days of each run (learning_starts_days of them warm-up)."),
    rounds: int = typer.Option(2, min=1, help="Runs of each, interleaved."),
    num_cpus: int | None = typer.Option(None, help="CPUs for the embedded Ray (default: all)."),
    marginal: bool = typer.Option(False, help="Also run both at half the days: rates without fixed costs."),
    as_json: bool = typer.Option(False, "--json"),
) -> None:
    """Real days/s of the Online SAC protocol: the suite (a Tune trial) against plain torch."""
    from rllib_office.orchestration.bench.protocol import bench_protocol

    r = bench_protocol(real_days, rounds, num_cpus, marginal)
    if as_json:
        typer.echo(json.dumps(r.as_dict()))
        return
    typer.echo(f"{r.real_days} real days per run, {rounds} rounds interleaved, torch threads {r.torch_threads}")
    typer.echo("suite (Tune trial) " + "  ".join(f"{v:6.1f}" for v in r.suite_days_per_s) + "  real days/s")
    typer.echo("plain torch        " + "  ".join(f"{v:6.1f}" for v in r.torch_days_per_s) + "  real days/s")
    typer.echo("suite, of CPU time " + "  ".join(f"{v:6.1f}" for v in r.suite_days_per_cpu_s) + "  real days/CPU-s")
    typer.echo("torch, of CPU time " + "  ".join(f"{v:6.1f}" for v in r.torch_days_per_cpu_s) + "  real days/CPU-s")
    typer.echo(f"ratio {r.ratio:.2f} (wall), {r.cpu_ratio:.2f} (CPU)")
    if r.marginal:
        m = r.marginal
        typer.echo(
            f"marginal ({m['days']:.0f} days more): suite {m['suite_wall_days_per_s']:.1f} days/s, "
            f"{m['suite_cpu_days_per_s']:.1f} days/CPU-s; torch {m['torch_wall_days_per_s']:.1f} days/s, "
            f"{m['torch_cpu_days_per_s']:.1f} days/CPU-s; ratio {m['ratio']:.2f} (wall), {m['cpu_ratio']:.2f} (CPU)"
        )


@bench_app.command("env")
@user_errors
def bench_env_cmd(
    days: int = typer.Option(50_000, min=1000, help="Steps per scenario."),
    scenario: list[str] = typer.Option(
        ["paper", "officelearn-2021", "officelearn-2021-noisy", "mixed-office", "officelearn-2021-rtp"],
        "--scenario",
        "-s",
        help="Scenario name or YAML path (repeat the option for several).",
    ),
    as_json: bool = typer.Option(False, "--json"),
) -> None:
    """Days per second of env.step: the paper's offices and the harder ones (docs/offices.md)."""
    from rllib_office.orchestration.bench.env import bench_env

    results = [bench_env(name, days) for name in scenario]
    if as_json:
        typer.echo(json.dumps({r.scenario: {"people": r.people, "days_per_s": r.days_per_s} for r in results}))
        return
    for r in results:
        typer.echo(f"{r.scenario:<24} {r.people:>4} people  {r.days_per_s:>10,.0f} days/s  ({r.days} days)")


# -- bench dataset (rllib_office.data) -------------------------------------------------------------
@bench_app.command("dataset")
@user_errors
def bench_dataset_cmd(
    config: str = typer.Option("paper", help="Dataset config to generate (into a temporary folder)."),
    num_cpus: int | None = typer.Option(None, "--num-cpus", help="CPUs for Ray (default: all)."),
    as_json: bool = typer.Option(False, "--json"),
) -> None:
    """Wall time and peak memory of generating and writing a dataset (default: the 768k paper one)."""
    from rllib_office.data.bench import bench_dataset

    r = bench_dataset(config, num_cpus=checked_cpus(num_cpus))
    if as_json:
        typer.echo(json.dumps(r.as_dict()))
        return
    typer.echo(
        f"{r.config}: {r.transitions:,} rows, {r.files} files, {r.bytes / 1e6:.0f} MB in {r.generate_s:.1f} s "
        f"({r.rows_per_s:,.0f} rows/s; Ray start {r.ray_start_s:.1f} s more)\n"
        f"peak RSS: driver + {r.workers} workers {r.work_peak_rss_bytes / 2**30:.2f} GiB; "
        f"driver + all Ray processes {r.tree_peak_rss_bytes / 2**30:.2f} GiB"
    )


# -- end bench dataset ------------------------------------------------------------------------------


# -- sweep, report, submit (rllib_office.orchestration: sweeps, reports, the cluster) -------------
@app.command()
@user_errors
def sweep(
    config: str = typer.Argument(..., help="A sweep: a name in tune_configs/sweeps/ or a YAML path."),
    out: str | None = typer.Option(
        None, "--out", "-o", help="Tune experiment folder or storage URI (s3://...; default results/sweeps/NAME)."
    ),
    resume: bool = typer.Option(False, "--resume", help="Continue an interrupted sweep in --out."),
    set_: list[str] = typer.Option([], "--set", help="Override a sweep field: --set grid.seed=[0,1]"),
    num_cpus: int | None = typer.Option(None, help="CPUs for the embedded Ray (default: all; none on a cluster)."),
    tensorboard: bool = typer.Option(False, "--tensorboard", help="Also write TensorBoard event files (slower)."),
) -> None:
    """A Ray Tune experiment of many trials (experiments x grid x seeds); tables per trial."""
    from rllib_office.config_files import parse_sets
    from rllib_office.orchestration.config.sweep import load_sweep
    from rllib_office.orchestration.training.sweep import SweepIncomplete, run_sweep
    from rllib_office.storage import StorageUnavailable, location

    num_cpus = checked_cpus(num_cpus)
    resolved = load_sweep(config, parse_sets(set_))
    out = out or str(Path("results/sweeps") / resolved.sweep.name)
    try:
        trials = run_sweep(resolved, out, resume=resume, num_cpus=num_cpus, tensorboard=tensorboard)
    except SweepIncomplete as exc:
        typer.echo(f"rllib-office: sweep incomplete: {exc}", err=True)
        raise typer.Exit(1) from None
    except StorageUnavailable as exc:  # outside the trials' push (a pull, a listing): the same resume
        typer.echo(f"rllib-office: sweep incomplete: {exc}; once it answers, continue with --resume", err=True)
        raise typer.Exit(1) from None
    typer.echo(f"{len(trials)} trials finished in {location(out).ref}; next: rllib-office report {out}")


@app.command("ls")
@user_errors
def ls_trials(
    experiment_dir: Path = typer.Argument(
        ..., help="A sweep folder, a `train` run folder or a Tune experiment folder."
    ),
) -> None:
    """The trials of a sweep or run, as `tune ls` lists them (any relative or absolute path)."""
    from rllib_office.orchestration.training.listing import list_trials

    list_trials(experiment_dir)


@app.command()
@user_errors
def report(
    experiment_dir: str = typer.Argument(
        ..., help="A sweep folder (rllib-office sweep --out), a run folder (rllib-office train --out) or a storage URI."
    ),
) -> None:
    """Figures and results.md in DIR/report: cost_vs_real_days.png, policy_vs_real_days.png and
    cost_first_1000_days.png (each seed thin, the mean bold), the full table beside the paper's
    figures; the terminal gets the table's main columns."""
    from rllib_office.orchestration.report.build import build_report
    from rllib_office.orchestration.report.terminal import results_table
    from rllib_office.storage import location

    loc = location(experiment_dir)
    loc.pull()  # a URI's tables (no checkpoints) into this machine's mirror; the report goes back
    out = build_report(loc.local)
    loc.push(sub=out.name)
    typer.echo(results_table(json.loads((out / "results.json").read_text())))
    where = loc.child(out.name).ref
    typer.echo(f"every column, the savings and the paper's figures: {where}/results.md")
    typer.echo(f"figures: {where}/*.png")


@app.command()
@user_errors
def export(
    sweep_dir: str = typer.Argument(..., help="A finished sweep folder or storage URI (rllib-office sweep --out)."),
    dest: Path = typer.Argument(..., help="Where to keep its tables, e.g. docs/results/NAME."),
    add: bool = typer.Option(False, "--add", help="Add its trials to those of the same sweep kept in DEST."),
) -> None:
    """Copy a sweep's tables and summaries (no checkpoints) so `rllib-office report DEST` regenerates its report."""
    from rllib_office.orchestration.report.export import add_tables, export_tables
    from rllib_office.storage import location

    loc = location(sweep_dir)
    loc.pull()
    trials = add_tables(loc.local, dest) if add else export_tables(loc.local, dest)
    typer.echo(f"{len(trials)} trials' tables in {dest}; rllib-office report {dest} regenerates the report")


@app.command("export-weights")
@user_errors
def export_weights(
    run: Path = typer.Argument(..., help="A finished pretraining run folder (rllib-office train ... --out RUN)."),
    out: Path = typer.Argument(..., help="The bundle folder to write (module.safetensors, bundle.json)."),
) -> None:
    """A pretraining's weights as a bundle an experiment's `init_from` takes: safetensors (no
    pickled code), its sha256 and what made it beside, checked on every load."""
    from rllib_office.orchestration.training.pretrained import export_pretraining

    meta = export_pretraining(run, out)
    typer.echo(f"wrote {out} (sha256 {meta['sha256'][:12]}...): fine-tune it with --set init_from={out}")


@app.command(context_settings={"allow_extra_args": True, "ignore_unknown_options": True})
@user_errors
def submit(
    ctx: typer.Context,
    address: str | None = typer.Option(None, help="The cluster's dashboard (default $RAY_ADDRESS or 127.0.0.1:8265)."),
    token_file: Path | None = typer.Option(None, help="Ray's auth token file (default ~/.ray/auth_token if any)."),
    wait: bool = typer.Option(True, "--wait/--no-wait", help="Follow the job's logs until it ends."),
    dry_run: bool = typer.Option(False, "--dry-run", help="Print the `ray job submit` command only."),
) -> None:
    """Run an rllib-office command on a Ray cluster: `rllib-office submit -- sweep paper_figure`."""
    from rllib_office.orchestration.cluster.submit import submit as submit_job

    raise typer.Exit(submit_job(list(ctx.args), address, token_file, wait, dry_run))


@bench_app.command("sweep")
@user_errors
def bench_sweep_cmd(
    fraction_dir: Path = typer.Argument(..., help="A finished sweep of the same experiments on fewer days/seeds."),
    full: str = typer.Option("paper_figure", help="The sweep whose wall time to extrapolate."),
    pretrain_s: float = typer.Option(0.0, help="Seconds of pretraining to add (0: the checkpoint exists)."),
    as_json: bool = typer.Option(False, "--json"),
) -> None:
    """A whole sweep's wall time on this machine, extrapolated from a measured fraction of it."""
    from rllib_office.orchestration.bench.sweep import extrapolate
    from rllib_office.orchestration.config.sweep import load_sweep

    r = extrapolate(load_sweep(full), fraction_dir, pretrain_s)
    if as_json:
        typer.echo(json.dumps(r, indent=2))
        return
    for name, f in r["fits"].items():
        typer.echo(
            f"{name:<22} measured {f['measured_days']:>6,} days in {f['measured_s']:>5.0f} s; "
            f"{f['s_per_1000_days_trained']:.0f} s per 1000 days trained on (real + planning; "
            f"{f['planning_days']:,} planning days in all) -> {r['per_trial_s'][name]:,.0f} s a trial"
        )
    typer.echo(
        f"{r['sweep']}: {r['trials']} trials, {r['concurrency']} at a time, overhead x{r['overhead_factor']:.2f}, "
        f"+ {r['pretrain_s']:.0f} s pretraining: "
        f"{r['wall_s']:,.0f} s = {r['wall_s'] / 3600:.1f} h"
    )


# -- end sweep, report, submit ----------------------------------------------------------------------


# -- planning model (rllib_office.planning) ---------------------------------------------------------
planning_app = typer.Typer(no_args_is_help=True, help="DAgger's planning model: fit it, report its error, save it.")
app.add_typer(planning_app, name="planning")


@planning_app.command("train")
@user_errors
def planning_train(
    config: str = typer.Argument("planning_model", help="A name in tune_configs/planning/ or a YAML path."),
    out: Path = typer.Option(..., "--out", "-o", help="Folder to save the model in (model.pt, metadata.json)."),
    set_: list[str] = typer.Option([], "--set", help="Override a field: --set seed=1"),
    as_json: bool = typer.Option(False, "--json", help="Print the training report as JSON."),
) -> None:
    """Fit the planning model on its random target-office days; print its error in Wh and $/day."""
    from rllib_office.config_files import parse_sets
    from rllib_office.planning.config import load_planning_config
    from rllib_office.planning.fit import report_text, train_planning_model
    from rllib_office.planning.model import METADATA_FILE

    if (out / METADATA_FILE).exists():
        raise ConfigError(f"--out: {out} already holds a planning model; choose another folder")
    model = train_planning_model(load_planning_config(config, parse_sets(set_)))
    model.save(out)
    typer.echo(json.dumps(model.report, indent=2) if as_json else report_text(model.report))
    typer.echo(f"saved in {out}")


# -- end planning model -----------------------------------------------------------------------------


# -- the advisor (docs/deploy.md) -------------------------------------------------------------------
def _price_list(prices: str | None) -> list[float] | None:
    if prices is None:
        return None
    try:
        return [float(x) for x in prices.split(",")]
    except ValueError:
        raise ConfigError(f"--prices: 10 comma-separated numbers in $/kWh (got {prices!r})") from None


@app.command("advise-init")
@user_errors
def advise_init(
    state_dir: Path = typer.Argument(..., help="The advisor's state folder to make (refused if it holds one)."),
    experiment: str = typer.Option(..., "--experiment", "-e", help="The controller: an experiment name or YAML."),
    set_: list[str] = typer.Option([], "--set", help="Override a field: --set scenario=paper --set seed=3"),
) -> None:
    """Make an advisor state folder: the office and the controller (a day-by-day experiment kind)."""
    from rllib_office.config_files import parse_sets
    from rllib_office.orchestration.advisor.advise import check_advisable
    from rllib_office.orchestration.advisor.state import init_state
    from rllib_office.orchestration.config.experiment import load_experiment
    from rllib_office.orchestration.training.resolve import resolve

    exp = load_experiment(experiment, parse_sets(set_))
    check_advisable(exp)
    resolve(exp)  # a checkpoint or dataset it names and cannot find: one line now, not on the first evening
    init_state(state_dir, exp)
    typer.echo(f"advisor state in {state_dir}: {exp.kind} on office {exp.office.name!r}, seed {exp.seed}")


@app.command()
@user_errors
def advise(
    state_dir: Path = typer.Argument(..., help="The advisor's state folder (rllib-office advise-init)."),
    log: Path | None = typer.Option(
        None, "--log", "-l", help="The meter's day log (.csv or .parquet, docs/deploy.md)."
    ),
    prices: str | None = typer.Option(
        None, "--prices", help="Tomorrow's 10 prices in $/kWh, comma-separated (default: the office's fixed tariff)."
    ),
    as_json: bool = typer.Option(False, "--json", help="Print a JSON object instead of text."),
) -> None:
    """Append the log's new days, refit the controller, print tomorrow's points and predicted bill."""
    from rllib_office.orchestration.advisor.advise import run_advice

    advice = run_advice(state_dir, log, _price_list(prices))
    typer.echo(json.dumps(advice.as_dict()) if as_json else advice.text())


@app.command()
@user_errors
def serve(
    state_dir: Path = typer.Argument(..., help="The advisor's state folder (rllib-office advise-init)."),
    port: int = typer.Option(8000, help="The port on 127.0.0.1 (the only interface served)."),
    token_file: Path | None = typer.Option(None, help="The token requests carry (default: $RAY_AUTH_TOKEN, ...)."),
) -> None:
    """Serve the advisor over HTTP on 127.0.0.1 (Ray Serve): POST /day, GET /advice, with a token."""
    import time

    from rllib_office.orchestration.advisor.serve import HOST, serve_token, start_advisor
    from rllib_office.ray_setup import init_ray

    token = serve_token(token_file)
    init_ray(num_cpus=1)
    start_advisor(state_dir, token, port)
    typer.echo(f"advisor on http://{HOST}:{port} (GET /advice, POST /day; Authorization: Bearer TOKEN); Ctrl-C stops")
    try:
        while True:
            time.sleep(3600)
    except KeyboardInterrupt:
        pass


@app.command("advise-rehearse")
@user_errors
def advise_rehearse(
    state_dir: Path = typer.Argument(..., help="A fresh advisor state folder (rllib-office advise-init)."),
    days: int = typer.Option(..., "--days", "-n", help="Days of the simulated office to advise."),
    log: Path = typer.Option(..., "--log", "-l", help="Where the simulated office writes its meter log (.csv)."),
) -> None:
    """Rehearse on the state's office, simulated: it deploys each advice and logs its day, the advisor reads it."""
    from rllib_office.orchestration.advisor.rehearse import rehearse

    typer.echo(rehearse(state_dir, days, log).text())


@bench_app.command("advise")
@user_errors
def bench_advise_cmd(
    experiment: str = typer.Option("cmaes", "--experiment", "-e", help="A day-by-day experiment name or YAML."),
    set_: list[str] = typer.Option([], "--set", help="Override a field: --set scenario=paper"),
    days: int = typer.Option(1000, help="Days of meter log before the timed advice."),
    keep: Path | None = typer.Option(
        None, "--keep", help="Keep the state folder and its log here (KEEP/state, KEEP/day_log.csv)."
    ),
) -> None:
    """Seconds of one day's advice with a long meter log (in process, and as the command)."""
    from rllib_office.config_files import parse_sets
    from rllib_office.orchestration.advisor.advise import check_advisable
    from rllib_office.orchestration.bench.advisor import bench_advise
    from rllib_office.orchestration.config.experiment import load_experiment

    exp = load_experiment(experiment, parse_sets(set_))
    check_advisable(exp)
    if keep is not None and keep.exists():
        raise ConfigError(f"--keep: {keep} exists; name a new folder")
    r = bench_advise(exp, days, keep)
    typer.echo(
        f"{r.kind} on {r.scenario}, {r.log_days} days of log: advice {r.in_process_s:.2f} s in process "
        f"({r.in_process_cpu_s:.2f} s CPU), {r.command_s:.2f} s as `rllib-office advise` in a fresh Python "
        f"on the next day, {r.log_days + 1} days of log ({r.command_cpu_s:.2f} s CPU)"
    )


# -- end advisor ------------------------------------------------------------------------------------


def main() -> None:
    app(prog_name="rllib-office")


if __name__ == "__main__":
    sys.exit(main())
