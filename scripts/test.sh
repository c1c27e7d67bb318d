#!/usr/bin/env bash
# The README's test command: set up .venv if needed, then lint and run the whole suite, two test
# files at a time (pytest-xdist; a file's tests stay on one worker, so its fixtures are made once),
# handed out in collection order: the longest files first (tests/conftest.py, LONGEST_FIRST).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
.venv/bin/ruff check rllib_office tests scripts
exec .venv/bin/python -m pytest -n 2 --dist loadfile --no-loadscope-reorder "$@"
