"""`rllib-office submit -- COMMAND ...`: any rllib-office command as a Ray job on a cluster.

`ray job submit` with a `runtime_env` whose working_dir is this repository (the package and
tune_configs/, without the virtualenv, results and datasets), so the cluster runs this code
and not whatever copy its image holds. Ray 2.60 authenticates with a token by default: the
token comes from `--token-file`, `$RAY_AUTH_TOKEN`, `$RAY_AUTH_TOKEN_PATH` or `~/.ray/auth_token`
(what `ray get-auth-token --generate` writes), and `RAY_AUTH_MODE=token` is set for the CLI when
one is found; an explicit `$RAY_AUTH_MODE` (e.g. `disabled`, for a cluster started so) wins.
"""

from __future__ import annotations

import json
import os
import shlex
import subprocess
import sys
from pathlib import Path

from rllib_office.errors import ConfigError
from rllib_office.paths import PACKAGE_DIR
from rllib_office.ray_setup import _QUIET_ENV

REPO_DIR = PACKAGE_DIR.parent
# Never uploaded: big, machine-specific or generated (results and datasets live on the cluster's storage).
EXCLUDES = [".venv", "results", "offline_data", ".git", "*.egg-info", "__pycache__", ".pytest_cache", ".ruff_cache"]
DEFAULT_ADDRESS = "http://127.0.0.1:8265"
DEFAULT_TOKEN_FILE = Path.home() / ".ray" / "auth_token"


def runtime_env() -> dict:
    """The job's runtime_env: this repository as working_dir, the suite's quiet Ray settings."""
    return {"working_dir": str(REPO_DIR), "excludes": EXCLUDES, "env_vars": dict(_QUIET_ENV)}


def auth_env(token_file: Path | None, environ: dict[str, str] | None = None) -> dict[str, str]:
    """The environment `ray job submit` runs in, with Ray 2.60's token authentication set up."""
    env = dict(os.environ if environ is None else environ)
    if token_file is not None:
        if not token_file.is_file():
            raise ConfigError(f"--token-file: {str(token_file)!r} does not exist")
        env["RAY_AUTH_TOKEN_PATH"] = str(token_file.resolve())
        env["RAY_AUTH_MODE"] = "token"
    elif "RAY_AUTH_MODE" not in env:
        found = env.get("RAY_AUTH_TOKEN") or env.get("RAY_AUTH_TOKEN_PATH") or DEFAULT_TOKEN_FILE.is_file()
        if found:
            env["RAY_AUTH_MODE"] = "token"
    return env


def submit_command(args: list[str], address: str, wait: bool = True) -> list[str]:
    """The `ray job submit` command line running `python -m rllib_office.cli ARGS` on the cluster."""
    if not args:
        raise ConfigError("submit: give the rllib-office command to run, e.g. `-- sweep paper_figure_smoke`")
    ray = Path(sys.executable).parent / "ray"
    cmd = [str(ray), "job", "submit", "--address", address, "--runtime-env-json", json.dumps(runtime_env())]
    if not wait:
        cmd.append("--no-wait")
    return [*cmd, "--", "python", "-m", "rllib_office.cli", *args]


def submit(args: list[str], address: str | None, token_file: Path | None, wait: bool, dry_run: bool) -> int:
    """Submit (or, with `dry_run`, print) the job; returns `ray job submit`'s exit code."""
    env = auth_env(token_file)
    cmd = submit_command(args, address or env.get("RAY_ADDRESS") or DEFAULT_ADDRESS, wait)
    if dry_run:
        print(f"RAY_AUTH_MODE={env.get('RAY_AUTH_MODE', '')} " + shlex.join(cmd))
        return 0
    return subprocess.run(cmd, env=env, check=False).returncode
