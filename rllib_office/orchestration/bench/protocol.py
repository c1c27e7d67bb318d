"""`rllib-office bench protocol`: real days/s of the Online SAC protocol, suite against plain torch.

One process runs, interleaved (so a busy machine slows both alike):
- suite: `run_experiment` of `online_sac.yaml` with `online.real_days` set, as `rllib-office
  train` runs it (a Tune trial); its rate is real days over the trial's `time_total_s` (Tune's
  start and the summary's baselines are left out: they do not grow with the days);
- torch: a plain loop of the same protocol: the same office, `days_per_iteration` envs deployed
  with one policy, the same warm-up, `updates_per_day` updates of `TorchSAC` (the same nets,
  batch, loss) per real day from a uniform replay buffer, the same evaluations, one day-table
  row per day. It runs with the torch threads Ray gives a one-CPU worker (the trial's request),
  so both do their arithmetic alike.

Wall time on a machine that others load tells more about them than about the code, so the
bench also reports CPU time: the trial's process (read from /proc while it runs, Linux only)
and the torch loop's thread. The trial's CPU time includes its fixed costs (importing Ray and
torch, building the algorithm); `--marginal` runs each protocol also at about half the days,
and the rates of the difference leave every fixed cost out (the learning phase's speed).
"""

from __future__ import annotations

import os
import tempfile
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np

from rllib_office.orchestration.config.experiment import Experiment, load_experiment
from rllib_office.paths import CONFIG_DIR


@dataclass(frozen=True)
class ProtocolBench:
    real_days: int
    suite_days_per_s: list[float]  # one per round, of wall time
    torch_days_per_s: list[float]
    suite_days_per_cpu_s: list[float]  # the same, of CPU time (NaN where /proc is not readable)
    torch_days_per_cpu_s: list[float]
    torch_threads: int
    marginal: dict[str, float] | None = None  # days/s of (long - short) runs: wall and CPU, suite and torch

    @staticmethod
    def _ratio(suite: list[float], torch: list[float]) -> float:
        """Suite over torch, of the rounds' total times (each round ran both)."""
        return sum(1 / r for r in torch) / sum(1 / r for r in suite)

    @property
    def ratio(self) -> float:
        return self._ratio(self.suite_days_per_s, self.torch_days_per_s)

    @property
    def cpu_ratio(self) -> float:
        return self._ratio(self.suite_days_per_cpu_s, self.torch_days_per_cpu_s)

    def as_dict(self) -> dict:
        return {**asdict(self), "ratio": self.ratio, "cpu_ratio": self.cpu_ratio}


def _suite_run(exp: Experiment, out: Path) -> tuple[float, float]:
    """Wall (the trial's time_total_s) and CPU seconds of one `train` run of `exp`."""
    from rllib_office.orchestration.training.train import run_experiment

    cpu = _TrialCPU()
    cpu.start()
    summary = run_experiment(exp, out, progress=False)
    return float(summary["wall_time_s"]), cpu.seconds()


@contextmanager
def torch_threads(threads: int) -> Iterator[None]:
    """torch at `threads` threads inside the block, as many as before after it."""
    import torch

    before = torch.get_num_threads()
    torch.set_num_threads(threads)
    try:
        yield
    finally:
        torch.set_num_threads(before)


def _torch_run(exp: Experiment, threads: int) -> tuple[float, float]:
    """Wall and CPU seconds of the plain-torch loop of `exp`, at `threads` torch threads."""
    with torch_threads(threads):
        clock = time.thread_time if threads == 1 else time.process_time  # torch's work, on this thread
        cpu0 = clock()
        seconds, _, _ = torch_protocol(exp, seed=exp.seed)
        return seconds, clock() - cpu0


def torch_protocol(exp: Experiment, seed: int = 0) -> tuple[float, int, int]:
    """Seconds, real days and updates of a plain-torch run of `exp`'s online protocol (see the
    module docstring)."""
    import torch

    from rllib_office.control.tables import day_row
    from rllib_office.rl.torch_reference import TorchSAC
    from rllib_office.sim.env import OfficeEnv

    o, s = exp.online, exp.sac
    env_config = {"scenario": exp.scenario, **exp.scenario_overrides}
    envs = [OfficeEnv(**env_config) for _ in range(o.days_per_iteration)]
    eval_env = OfficeEnv(**env_config)
    obs_dim, act_dim = envs[0].observation_space.shape[0], envs[0].action_space.shape[0]
    torch.manual_seed(seed)
    sac = TorchSAC(obs_dim, act_dim, list(s.hidden), s.activation, s.actor_lr, s.gamma, s.tau)
    cap = o.replay_capacity
    buf = {
        "obs": np.zeros((cap, obs_dim), np.float32),
        "actions": np.zeros((cap, act_dim), np.float32),
        "rewards": np.zeros(cap, np.float32),
        "new_obs": np.zeros((cap, obs_dim), np.float32),
        "terminateds": np.zeros(cap, np.float32),
    }
    rng = np.random.default_rng(seed)
    start = time.perf_counter()
    obs = np.stack([env.reset(seed=seed + i)[0] for i, env in enumerate(envs)]).astype(np.float32)
    days, credit, rows, updates = 0, 0.0, [], 0
    while days < o.real_days:
        with torch.no_grad():
            actions = sac._sample(torch.as_tensor(obs))[0].numpy()
        new_obs = np.empty_like(obs)
        for i, env in enumerate(envs):
            nxt, reward, terminated, truncated, info = env.step(actions[i])
            k = (days + i) % cap
            buf["obs"][k], buf["actions"][k], buf["rewards"][k] = obs[i], actions[i], reward
            buf["new_obs"][k], buf["terminateds"][k] = nxt, float(terminated)
            rows.append(day_row(days + i, days // o.days_per_iteration, info, reward))
            new_obs[i] = env.reset()[0] if terminated or truncated else nxt
        obs, days = new_obs, days + len(envs)
        size = min(days, cap)
        if size >= o.learning_starts_days:
            credit += o.updates_per_day * len(envs)
            n = int(np.floor(credit + 1e-9))
            credit -= n
            idx = rng.integers(0, size, n * s.batch_size)
            batch = {key: torch.as_tensor(v[idx]) for key, v in buf.items()}
            for j in range(n):
                sac.update({key: v[j * s.batch_size : (j + 1) * s.batch_size] for key, v in batch.items()})
            updates += n
        if days // o.eval_every_days != (days - len(envs)) // o.eval_every_days:
            eval_obs, _ = eval_env.reset(seed=seed)
            for _ in range(o.eval_days):
                with torch.no_grad():
                    mean = sac.actor(torch.as_tensor(eval_obs, dtype=torch.float32)[None]).chunk(2, -1)[0]
                eval_obs, *_ = eval_env.step(torch.tanh(mean)[0].numpy())
    return time.perf_counter() - start, len(rows), updates


TRIAL_PROCESSES = (b"ray::TrainTrial", b"ray::ResourceTrainable")  # what ps shows for a train trial


class _TrialCPU(threading.Thread):
    """Polls the CPU seconds of this process's Tune-trial descendants (`ray::TrainTrial`, or
    `ray::ResourceTrainable` as `tune.with_resources` names it; the `ray::OfficeSAC` of the old
    layout never matched after the trainable became TrainTrial, and the CPU column read NaN)."""

    def __init__(self, every_s: float = 0.25) -> None:
        super().__init__(daemon=True)
        self.every_s, self.seen, self.done = every_s, {}, threading.Event()
        self.tick = os.sysconf("SC_CLK_TCK")

    @staticmethod
    def _stat(pid: str) -> list[str]:
        text = Path(f"/proc/{pid}/stat").read_text()
        return text[text.rindex(")") + 2 :].split()  # fields from the 3rd on (the name may hold spaces)

    def _is_ours(self, pid: str) -> bool:
        me, hops = os.getpid(), 0
        while pid not in ("0", "1") and hops < 20:
            pid, hops = self._stat(pid)[1], hops + 1  # the parent
            if int(pid) == me:
                return True
        return False

    def run(self) -> None:
        while not self.done.wait(self.every_s):
            for entry in Path("/proc").iterdir():
                try:
                    if entry.name.isdigit() and (entry / "cmdline").read_bytes().startswith(TRIAL_PROCESSES):
                        if entry.name in self.seen or self._is_ours(entry.name):
                            f = self._stat(entry.name)
                            self.seen[entry.name] = (int(f[11]) + int(f[12])) / self.tick  # utime + stime
                except (OSError, IndexError, ValueError):
                    continue

    def seconds(self) -> float:
        self.done.set()
        self.join()
        return sum(self.seen.values()) if self.seen else float("nan")


def torch_threads_of_a_trial() -> int:
    """torch's threads in a one-CPU Ray worker (Ray sets OMP_NUM_THREADS to its CPUs)."""
    import ray

    @ray.remote(num_cpus=1)
    def threads() -> int:
        import torch

        return torch.get_num_threads()

    return int(ray.get(threads.remote()))


def bench_protocol(
    real_days: int = 1000, rounds: int = 2, num_cpus: int | None = None, marginal: bool = False
) -> ProtocolBench:
    """`rounds` runs of each, interleaved (suite, torch, suite, torch, ...); with `marginal`, each
    round also runs both at about half the days (see the module docstring)."""
    from rllib_office.ray_setup import init_ray

    def experiment(days: int) -> Experiment:
        return load_experiment(CONFIG_DIR / "experiments" / "online_sac.yaml", {"online": {"real_days": days}})

    exp = experiment(real_days)
    o = exp.online
    short = o.learning_starts_days + (real_days - o.learning_starts_days) // 2
    short = experiment(-(-short // o.days_per_iteration) * o.days_per_iteration)
    init_ray(num_cpus=num_cpus)
    threads = torch_threads_of_a_trial()
    runs: dict[str, list[tuple[float, float]]] = {"suite": [], "torch": [], "suite_short": [], "torch_short": []}
    with tempfile.TemporaryDirectory() as tmp:
        for r in range(rounds):
            runs["suite"].append(_suite_run(exp, Path(tmp) / f"run{r}"))
            runs["torch"].append(_torch_run(exp, threads))
            if marginal:
                runs["suite_short"].append(_suite_run(short, Path(tmp) / f"short{r}"))
                runs["torch_short"].append(_torch_run(short, threads))
    extra = None
    if marginal:
        days = real_days - short.online.real_days
        extra = {}
        for who in ("suite", "torch"):
            for i, clock in enumerate(("wall", "cpu")):
                spent = sum(t[i] for t in runs[who]) - sum(t[i] for t in runs[f"{who}_short"])
                extra[f"{who}_{clock}_days_per_s"] = days * rounds / spent
        extra["ratio"] = extra["suite_wall_days_per_s"] / extra["torch_wall_days_per_s"]
        extra["cpu_ratio"] = extra["suite_cpu_days_per_s"] / extra["torch_cpu_days_per_s"]
        extra["days"] = days
    rate = {k: [real_days / t for t, _ in v] for k, v in runs.items()}
    cpu_rate = {k: [real_days / c for _, c in v] for k, v in runs.items()}
    return ProtocolBench(real_days, rate["suite"], rate["torch"], cpu_rate["suite"], cpu_rate["torch"], threads, extra)
