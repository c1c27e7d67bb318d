"""`rllib-office bench dataset`: wall time and peak memory of generating a dataset (the paper's).

Times Ray's start apart from the generation (planning, the shard tasks on cold workers,
writing, metadata, publishing). Memory is reported two ways: the peaks of the processes that do
the work (the driver's and each worker's own `ru_maxrss`, summed: an upper bound of their
simultaneous use), and the largest sum of resident memory over the driver and all its
descendants (Ray's GCS, raylet and workers), sampled every 0.1 s from /proc. Shared pages are
counted once per process, so both figures overstate slightly.
"""

from __future__ import annotations

import os
import resource
import tempfile
import threading
import time
from dataclasses import asdict, dataclass
from pathlib import Path

from rllib_office.data.generate import ShardResult, generate_dataset
from rllib_office.data.metadata import read_metadata
from rllib_office.paths import DATASET_DIR


@dataclass(frozen=True)
class DatasetBench:
    config: str
    transitions: int
    files: int
    bytes: int
    ray_start_s: float
    generate_s: float
    workers: int
    work_peak_rss_bytes: int  # driver + workers, each its own peak
    tree_peak_rss_bytes: int  # driver + every Ray process, sampled

    @property
    def rows_per_s(self) -> float:
        return self.transitions / self.generate_s

    def as_dict(self) -> dict[str, object]:
        return {**asdict(self), "rows_per_s": self.rows_per_s}


def _children() -> dict[int, list[int]]:
    tree: dict[int, list[int]] = {}
    for entry in os.scandir("/proc"):
        if entry.name.isdigit():
            try:
                stat = Path(entry.path, "stat").read_text()
            except OSError:
                continue
            ppid = int(stat.rsplit(")", 1)[1].split()[1])
            tree.setdefault(ppid, []).append(int(entry.name))
    return tree


def _tree_rss(root: int) -> int:
    """Resident bytes of `root` and all its descendants, now."""
    tree, todo, total = _children(), [root], 0
    while todo:
        pid = todo.pop()
        todo += tree.get(pid, [])
        try:
            for line in Path(f"/proc/{pid}/status").read_text().splitlines():
                if line.startswith("VmRSS:"):
                    total += int(line.split()[1]) * 1024
        except OSError:
            continue
    return total


class _PeakSampler(threading.Thread):
    def __init__(self, period_s: float = 0.1) -> None:
        super().__init__(daemon=True)
        self.period_s, self.peak, self._stop_event = period_s, 0, threading.Event()

    def run(self) -> None:
        while not self._stop_event.is_set():
            self.peak = max(self.peak, _tree_rss(os.getpid()))
            self._stop_event.wait(self.period_s)

    def stop(self) -> int:
        self._stop_event.set()
        self.join()
        return self.peak


def bench_dataset(config: str, num_cpus: int | None = None) -> DatasetBench:
    """Generate `config` into a temporary folder beside the real datasets, timed; then delete it."""
    from rllib_office.ray_setup import init_ray

    sampler = _PeakSampler()
    sampler.start()
    start = time.perf_counter()
    init_ray(num_cpus=num_cpus)
    ray_start = time.perf_counter() - start
    peaks: dict[int, int] = {}

    def record(result: ShardResult) -> None:
        peaks[result.pid] = max(peaks.get(result.pid, 0), result.peak_rss_bytes)

    DATASET_DIR.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(prefix=".bench-", dir=DATASET_DIR) as tmp:
        start = time.perf_counter()
        out = generate_dataset(config, Path(tmp) / "dataset", progress=False, on_result=record)
        generate = time.perf_counter() - start
        meta = read_metadata(out)
    tree_peak = sampler.stop()
    driver_peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss * 1024  # Linux reports KiB
    return DatasetBench(
        config=config,
        transitions=meta["counts"]["transitions"],
        files=len(meta["files"]),
        bytes=sum(f["bytes"] for f in meta["files"]),
        ray_start_s=ray_start,
        generate_s=generate,
        workers=len(peaks),
        work_peak_rss_bytes=driver_peak + sum(peaks.values()),
        tree_peak_rss_bytes=tree_peak,
    )
