"""Where results live: a folder on this machine, or a storage URI (`s3://`, `gs://`, any URI
pyarrow's filesystems take), for a Ray cluster whose nodes share no disk.

Tune is given the URI itself, so every node writes its trials' checkpoints there (Tune's own
convention). The suite's own files (experiment.json, summary.json, the day tables, sweep.json,
trials.json, the report) are written into a *mirror* of the URI on this machine, under
`$RLLIB_OFFICE_STAGE` (default: the cache folder's `stage/`), and pushed to the URI when a command
ends; a command that reads a URI (resume, report, a pretraining's checkpoint, a dataset) pulls
what it needs into the same mirror first. The mirror is a cache: safe to delete.

Credentials and endpoints are pyarrow's: `AWS_ACCESS_KEY_ID`, `AWS_SECRET_ACCESS_KEY`,
`AWS_DEFAULT_REGION`, `AWS_ENDPOINT_URL` (an S3-compatible server), and so on.

An endpoint that stops answering (a restart, a network cut) is waited for: every pull, push and
copy is retried, with growing pauses, for `$RLLIB_OFFICE_STORAGE_RETRY_S` seconds (default 120;
pyarrow's own client gives up after 3 quick attempts), then fails in one line
(`StorageUnavailable`) that the commands turn into what to run to continue. A push re-sends
whole files, so a retried one is never doubled.
"""

from __future__ import annotations

import fnmatch
import os
import re
import shutil
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TypeVar

from rllib_office.errors import ConfigError, RunIncomplete

T = TypeVar("T")
STAGE_ENV = "RLLIB_OFFICE_STAGE"
RETRY_ENV = "RLLIB_OFFICE_STORAGE_RETRY_S"
DEFAULT_RETRY_S = 120.0
_MAX_PAUSE_S = 10.0


class StorageUnavailable(RunIncomplete):
    """The storage endpoint did not answer within the retry window; nothing written here is lost
    (the mirror keeps it, the bucket keeps what it got): the command run again continues."""


def retry_seconds() -> float:
    """How long a storage operation is retried: `$RLLIB_OFFICE_STORAGE_RETRY_S`, default 120 s."""
    raw = os.environ.get(RETRY_ENV, "")
    try:
        seconds = float(raw) if raw else DEFAULT_RETRY_S
    except ValueError:
        raise ConfigError(f"${RETRY_ENV}: seconds, a number >= 0 (got {raw!r})") from None
    if not seconds >= 0:
        raise ConfigError(f"${RETRY_ENV}: seconds, a number >= 0 (got {raw!r})")
    return seconds


def retrying(uri: str, what: str, fn: Callable[[], T]) -> T:
    """`fn()`, retried while the storage raises OSError (pyarrow's error for an endpoint that does
    not answer), with pauses of 1, 2, 4... s up to the retry window; then one line."""
    window = retry_seconds()
    deadline, pause = time.monotonic() + window, 1.0
    while True:
        try:
            return fn()
        except OSError as exc:
            if time.monotonic() + pause > deadline:
                reason = " ".join(str(exc).split())[:200]
                raise StorageUnavailable(f"{uri}: {what} failed for {window:.0f} s ({reason})") from None
            time.sleep(pause)
            pause = min(2 * pause, _MAX_PAUSE_S)


CHECKPOINTS = "checkpoint_*"  # Tune's checkpoint folders: in the URI already, never pushed again
_SCHEME = re.compile(r"^([a-zA-Z][a-zA-Z0-9+.-]*)://")


def is_uri(ref: str | Path) -> bool:
    """A storage URI (`s3://bucket/key`), not a local path (`file://` counts as local)."""
    m = _SCHEME.match(str(ref))
    return m is not None and m[1].lower() != "file"


def absolute(ref: str) -> str:
    """A local path made absolute where the command runs; a URI as it is. Configs name folders
    relative to the command's folder, and Tune runs each trial in a working folder of its own,
    where the relative path names nothing."""
    return ref if is_uri(ref) else str(Path(ref).expanduser().resolve())


def stage_root() -> Path:
    from rllib_office.paths import cache_dir

    return Path(os.environ[STAGE_ENV]).expanduser() if os.environ.get(STAGE_ENV) else cache_dir() / "stage"


def _filesystem(uri: str) -> tuple[Any, str]:
    """pyarrow's filesystem of a URI and the path inside it, or a one-line error."""
    import pyarrow.fs as pafs

    try:
        return pafs.FileSystem.from_uri(uri)
    except Exception as exc:  # pyarrow raises ArrowInvalid, OSError... for an unusable URI
        raise ConfigError(f"{uri}: not a storage URI pyarrow can open ({exc})") from None


@dataclass(frozen=True)
class Location:
    """A command's `--out` (or a folder it reads): `local` is the folder it reads and writes
    (the path itself, or the URI's mirror); `tune_path` is what Tune gets."""

    local: Path
    uri: str | None = None

    @property
    def ref(self) -> str:
        """How summaries name it: the URI, which any node can read, else the absolute path."""
        return self.uri or str(self.local)

    @property
    def tune_path(self) -> str:
        return self.ref

    def child(self, name: str) -> Location:
        return Location(self.local / name, f"{self.uri.rstrip('/')}/{name}" if self.uri else None)

    def uri_for(self, fs_path: str) -> str:
        """A path inside this URI's filesystem (as Tune reports checkpoints) back to a URI."""
        scheme = _SCHEME.match(self.uri)[1]
        return f"{scheme}://{fs_path.lstrip('/')}"

    def pull(self, skip: tuple[str, ...] = (CHECKPOINTS,)) -> None:
        """The URI's files into a fresh mirror (none under a folder matching `skip`)."""
        if self.uri is None:
            return

        def fetch() -> None:
            shutil.rmtree(self.local, ignore_errors=True)
            _download(self.uri, self.local, skip)

        retrying(self.uri, "download", fetch)

    def push(self, sub: str | None = None, skip: tuple[str, ...] = (CHECKPOINTS,), last: str | None = None) -> None:
        """The mirror's files (or those under `sub`) to the URI, none under a folder matching `skip`;
        the top-level file `last` after all others (a dataset's metadata.json: its readers wait
        for it)."""
        if self.uri is None:
            return
        fs, root = _filesystem(self.uri)
        top = self.local / sub if sub else self.local
        files = sorted(p for p in top.rglob("*") if p.is_file())
        for file in sorted(files, key=lambda p: p == self.local / (last or "")):
            rel = file.relative_to(self.local)
            if any(fnmatch.fnmatch(part, pattern) for part in rel.parts[:-1] for pattern in skip):
                continue
            target = f"{root.rstrip('/')}/{rel.as_posix()}"
            retrying(self.uri, "upload", lambda file=file, target=target: _upload(fs, file, target))


def _upload(fs: Any, file: Path, target: str) -> None:
    """One file to the storage, whole (an S3 object is written on close, so a failed try leaves none)."""
    fs.create_dir(target.rsplit("/", 1)[0], recursive=True)
    with file.open("rb") as src, fs.open_output_stream(target) as dst:
        shutil.copyfileobj(src, dst)


def location(ref: str | Path) -> Location:
    """A local folder (made absolute) or a URI with its mirror under the stage."""
    if not is_uri(ref):
        return Location(Path(ref).expanduser().resolve())
    uri = str(ref).rstrip("/")
    scheme, rest = uri.split("://", 1)
    return Location(stage_root() / scheme / rest, uri)


def local_copy(ref: str | Path) -> Path:
    """A local folder or file as it is; a URI's folder or file downloaded whole into its mirror
    once (a checkpoint, a dataset, a summary), through a temporary name so that two trials on one
    node never read a half-written copy."""
    if not is_uri(ref):
        return Path(ref).expanduser().resolve()
    loc = location(ref)
    if loc.local.exists():
        return loc.local
    loc.local.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(dir=loc.local.parent, prefix=f".{loc.local.name}."))
    try:
        fs, path = _filesystem(loc.uri)
        import pyarrow.fs as pafs

        kind = retrying(loc.uri, "lookup", lambda: fs.get_file_info(path).type)
        if kind == pafs.FileType.NotFound:
            raise ConfigError(f"{loc.uri}: not found")
        done = tmp / "copy"

        def fetch() -> None:
            shutil.rmtree(done, ignore_errors=True)
            if kind == pafs.FileType.File:
                _copy_file(fs, path, done)
            else:
                _download(loc.uri, done, ())

        retrying(loc.uri, "download", fetch)
        try:
            os.replace(done, loc.local)
        except OSError:  # another trial on this node put the same copy there first
            if not loc.local.exists():
                raise
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    return loc.local


def parent_ref(ref: str) -> str:
    """The folder holding `ref`, for a path or a URI."""
    return ref.rstrip("/").rsplit("/", 1)[0] if is_uri(ref) else str(Path(ref).parent)


def base_name(ref: str) -> str:
    """The last part of a path or a URI (a checkpoint's or a trial's folder name)."""
    return ref.rstrip("/").rsplit("/", 1)[-1]


def exists(ref: str) -> bool:
    """Whether a file or folder is there, for a path or a URI."""
    if not is_uri(ref):
        return Path(ref).exists()
    import pyarrow.fs as pafs

    fs, path = _filesystem(ref)
    return retrying(ref, "lookup", lambda: fs.get_file_info(path).type) != pafs.FileType.NotFound


def _copy_file(fs: Any, path: str, target: Path) -> None:
    target.parent.mkdir(parents=True, exist_ok=True)
    with fs.open_input_stream(path) as src, target.open("wb") as dst:
        shutil.copyfileobj(src, dst)


def _download(uri: str, target: Path, skip: tuple[str, ...]) -> None:
    """Every file under `uri` into `target` (same layout), none under a folder matching `skip`."""
    import pyarrow.fs as pafs

    fs, root = _filesystem(uri)
    root = root.rstrip("/")
    target.mkdir(parents=True, exist_ok=True)
    for info in fs.get_file_info(pafs.FileSelector(root, recursive=True, allow_not_found=True)):
        if info.type != pafs.FileType.File:
            continue
        rel = info.path[len(root) :].lstrip("/")
        parts = rel.split("/")
        if any(fnmatch.fnmatch(part, pattern) for part in parts[:-1] for pattern in skip):
            continue
        _copy_file(fs, info.path, target / rel)
