#!/usr/bin/env bash
# The README's main command: set up .venv if needed, then the end-to-end run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
exec .venv/bin/rllib-office quickstart "$@"
