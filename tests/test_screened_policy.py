"""A trained SAC policy deployed through the model screen (kind `screened_policy`, docs/deploy.md):
its days are the checkpoint's deterministic action, or TOU's points where the screen fails. The
policy is the shipped bundle `pretrain_sac`: no training here."""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import own_session
from typer.testing import CliRunner

from rllib_office.cli import app
from rllib_office.control.meter_export import SimulatedMeter
from rllib_office.control.meter_log import write_day_log
from rllib_office.orchestration.advisor.advise import Advisor, run_advice
from rllib_office.orchestration.advisor.rehearse import rehearse
from rllib_office.orchestration.advisor.state import init_state
from rllib_office.orchestration.config.experiment import load_experiment
from rllib_office.orchestration.training.controllers import build_controller
from rllib_office.orchestration.training.resolve import resolve
from rllib_office.pretrained import SHIPPED_DIR
from rllib_office.sim.baselines import tou_action, tou_points

BUNDLE = SHIPPED_DIR / "pretrain_sac"
# A small screen: 3 members fit after 4 days (2 of the policy's, 2 of TOU's), briefly.
SMALL = {"members": 3, "first_fit_days": 4, "refit_every_days": 4, "model_overrides": {"max_epochs": 40}}


def _experiment(scenario: str, **options):
    return load_experiment("screened_policy", {"scenario": scenario, "screened_policy": {**SMALL, **options}})


def _bundle_action(tariff: np.ndarray) -> np.ndarray:
    """The bundle's deterministic action for an office whose observation is the day's price,
    from its safetensors alone: the policy MLP (tanh layers), the Gaussian's mean (the first 10
    outputs; RLlib's deterministic action of its squashed Gaussian), clipped to [-1, 1] as the
    env runners clip it."""
    from safetensors.numpy import load_file

    w = {
        k.removeprefix("default_policy/"): v.astype(np.float64)
        for k, v in load_file(BUNDLE / "module.safetensors").items()
    }
    h = np.asarray(tariff, np.float32).astype(np.float64)
    for layer in ("pi_encoder.net.0", "pi_encoder.net.2"):
        h = np.tanh(w[f"{layer}.weight"] @ h + w[f"{layer}.bias"])
    mean = (w["pi.weight"] @ h + w["pi.bias"])[:10]
    return np.clip(mean, -1.0, 1.0)


def _bundle_points(tariff: np.ndarray, points_max: float) -> np.ndarray:
    """The office's points of the bundle's action: points_max / 2 (a + 1)."""
    return points_max / 2.0 * (_bundle_action(tariff) + 1.0)


def test_advice_before_the_first_fit_is_the_checkpoints_deterministic_action(tmp_path: Path) -> None:
    """A fresh state: the screen has no model yet, says so, and the advice is the bundle's own
    deterministic action on tomorrow's tariff (the paper's office: every hour's kWh positive)."""
    exp = _experiment("paper")
    init_state(tmp_path / "state", exp)
    advice = run_advice(tmp_path / "state", None, None)
    office = exp.office
    expected = _bundle_points(office.tariff, office.points_max)
    assert advice.role == "unscreened" and "no model yet" in advice.why
    np.testing.assert_allclose(advice.points, expected, atol=1e-4)
    assert np.abs(expected - tou_points(office)).max() > 1.0  # the policy's points are not TOU's


def test_a_passing_screen_deploys_the_policy_and_a_failing_one_tou(tmp_path: Path) -> None:
    """After the first fit: on officelearn-2021 the bundle's policy saves against TOU (its own
    office), the screen passes and its days are the bundle's deterministic action; on the paper's
    office it costs more than TOU, the members' pessimistic bound is above zero and the advice is
    TOU's points, saying why."""
    exp = _experiment("officelearn-2021", kappa=0.0, days_per_iteration=6, real_days=6)
    loop = build_controller(resolve(exp))
    loop.train()
    roles = [loop.policy.choose(loop.env.observation()).role]  # the seventh day's choice
    points = np.stack(loop.day_log.frame()["points"])
    office = exp.office
    ours = _bundle_points(office.tariff, office.points_max)
    np.testing.assert_allclose(points[0::2][:2], np.stack([ours, ours]), atol=1e-4)  # days 0, 2: unscreened
    np.testing.assert_allclose(points[1:4:2], np.stack([tou_points(office)] * 2))  # days 1, 3: TOU's
    assert roles == ["policy"]
    np.testing.assert_allclose(points[4:], np.stack([ours, ours]), atol=1e-4)  # days 4, 5: the screen passed

    kappa = 1.0
    paper = _experiment("paper", kappa=kappa)
    init_state(tmp_path / "state", paper)
    advice = rehearse(tmp_path / "state", 6, tmp_path / "log.csv", progress=False)
    assert advice.role == "screened_out" and "failed the screen" in advice.why
    np.testing.assert_allclose(advice.points, tou_points(paper.office))
    policy = Advisor(tmp_path / "state").loop.policy
    g = paper.office.tariff
    bills = policy.member_bills(np.stack([_bundle_action(g), tou_action(paper.office, g)]), g)
    d = bills[:, 0] - bills[:, 1]
    assert d.mean() + kappa * d.std() > 0  # the screen's rule, by hand: the policy fails it


def test_a_missing_checkpoint_is_one_line_naming_the_field(tmp_path: Path) -> None:
    """`advise-init` with a checkpoint that is not there, and `advise` on a state whose checkpoint
    went away: exit 2, one line naming `init_from`."""
    runner = CliRunner()
    missing = runner.invoke(
        app, ["advise-init", str(tmp_path / "a"), "-e", "screened_policy", "--set", "init_from=/nowhere/run"]
    )
    assert missing.exit_code == 2, missing.output
    assert missing.stderr.count("\n") == 1 and "init_from: '/nowhere/run' is not a finished run" in missing.stderr
    assert not (tmp_path / "a").exists()
    shutil.copytree(BUNDLE, tmp_path / "bundle")
    made = runner.invoke(
        app, ["advise-init", str(tmp_path / "b"), "-e", "screened_policy", "--set", f"init_from={tmp_path / 'bundle'}"]
    )
    assert made.exit_code == 0, made.output
    shutil.rmtree(tmp_path / "bundle")
    gone = runner.invoke(app, ["advise", str(tmp_path / "b")])
    assert gone.exit_code == 2, gone.output
    assert gone.stderr.count("\n") == 1 and "init_from" in gone.stderr and str(tmp_path / "bundle") in gone.stderr


def test_the_advice_loads_the_policy_without_starting_ray(tmp_path: Path) -> None:
    """`rllib-office advise` in a fresh Python on a screened-policy state: RLlib's module is
    built in that process, and no Ray is started (no cluster, no workers)."""
    init_state(tmp_path / "state", _experiment("paper"))
    lines, loaded, ray_started = own_session.advise_in_fresh_python([tmp_path / "state", "--json"])
    assert json.loads(lines[-1])["role"] == "unscreened"
    assert "ray.rllib" in loaded and not ray_started


def test_a_later_evening_advises_without_loading_rllib(tmp_path: Path) -> None:
    """The policy's action of each tariff is kept in the state the first time its network is
    loaded: on the paper's office (one fixed tariff) the second evening's `rllib-office advise`,
    in a fresh Python, accepts the day and advises without importing Ray or RLlib, and its
    advice is the bundle's deterministic action and what the same state advises in process."""
    folder, log = tmp_path / "state", tmp_path / "log.csv"
    exp = _experiment("paper")
    init_state(folder, exp)
    meter = SimulatedMeter({"scenario": "paper"}, exp.seed)
    logged = meter.deploy(np.asarray(run_advice(folder, None, None).points))  # the first evening: no day yet
    write_day_log(logged, log)
    logged = logged.plus(meter.deploy(np.asarray(run_advice(folder, log, None).points)))  # day 0 accepted
    write_day_log(logged, log)
    lines, loaded, _ = own_session.advise_in_fresh_python([folder, "--log", log, "--json"])
    assert not own_session.loaded_of(loaded, ("ray",)), own_session.loaded_of(loaded, ("ray",))[:10]
    advice = json.loads(lines[-1])
    assert advice["new_days"] == 1 and advice["day"] == 2 and advice["role"] == "unscreened"
    office = exp.office
    np.testing.assert_allclose(advice["points"], _bundle_points(office.tariff, office.points_max), atol=1e-4)
    again = run_advice(folder, None, None)  # the same state, in this process
    assert (again.points, again.role) == (advice["points"], advice["role"])


def test_an_evening_after_the_first_fit_that_refits_nothing_imports_no_torch(tmp_path: Path) -> None:
    """After the ensemble's first fit (day 4), the evening that accepts day 5 refits nothing: a
    fresh Python screens the kept action with the members' numpy states (prediction.StackedMembers)
    without importing torch, Ray or RLlib, to the advice the same state gives in process."""
    folder, log = tmp_path / "state", tmp_path / "log.csv"
    exp = _experiment("paper")
    init_state(folder, exp)
    meter = SimulatedMeter({"scenario": "paper"}, exp.seed)
    logged = meter.deploy(np.asarray(run_advice(folder, None, None).points))
    while len(logged.points) < 5:
        write_day_log(logged, log)
        logged = logged.plus(meter.deploy(np.asarray(run_advice(folder, log, None).points)))
    write_day_log(logged, log)
    lines, loaded, _ = own_session.advise_in_fresh_python([folder, "--log", log, "--json"])
    assert not own_session.loaded_of(loaded, ("ray", "torch")), own_session.loaded_of(loaded, ("ray", "torch"))[:10]
    advice = json.loads(lines[-1])
    assert advice["new_days"] == 1 and advice["role"] in ("policy", "screened_out")
    assert advice["bill"]["source"].startswith("ensemble")
    again = run_advice(folder, None, None)
    assert (again.points, again.role) == (advice["points"], advice["role"])


def test_the_advisors_days_are_the_protocols(tmp_path: Path) -> None:
    """Rehearsed through the advisor (the state saved and loaded every day, the policy's module
    read again each time), the screened policy's 8 days on the paper's office are the protocol
    run's, points and bills exactly: the unscreened and TOU days, the fit at day 4, the screen's."""
    import pandas as pd

    exp = _experiment("paper", real_days=8, days_per_iteration=4)
    loop = build_controller(resolve(exp))
    while len(loop.day_log) < 8:
        loop.train()
    protocol = loop.day_log.frame()
    init_state(tmp_path / "state", exp)
    rehearse(tmp_path / "state", 8, tmp_path / "log.csv", progress=False)
    advisor = Advisor(tmp_path / "state").loop.day_log.frame()
    assert (np.stack(advisor["points"]) == np.stack(protocol["points"])).all()
    pd.testing.assert_frame_equal(advisor.drop(columns="points"), protocol.drop(columns="points"), check_exact=True)
    assert Advisor(tmp_path / "state").loop.policy.online.fits == 2


def test_the_kept_actions_are_dropped_when_the_checkpoint_changes(tmp_path: Path) -> None:
    """A restored policy acts from its kept actions without loading the network, unless the
    checkpoint it read them from changed since (here its bundle.json rewritten): then the network
    is loaded again, and its action is the same."""
    import pickle

    shutil.copytree(BUNDLE, tmp_path / "bundle")
    exp = load_experiment("screened_policy", {"scenario": "paper", "init_from": str(tmp_path / "bundle")})
    loop = build_controller(resolve(exp))
    loop.deploy_day()  # loads the network, keeps the tariff's action
    obs = loop.env.observation()
    kept = pickle.dumps(loop.policy)
    restored = pickle.loads(kept)
    a = restored.action(obs)
    assert restored._module is None  # acted from the kept action
    meta = tmp_path / "bundle" / "bundle.json"
    meta.write_text(meta.read_text() + "\n")
    changed = pickle.loads(kept)
    np.testing.assert_array_equal(changed.action(obs), a)
    assert changed._module is not None  # the checkpoint changed: the network was loaded again
