#!/usr/bin/env bash
# Any rllib-office command as a Ray job on a cluster, e.g.
#   RAY_ADDRESS=http://HEAD:8265 bash scripts/submit.sh sweep paper_figure --out /shared/results/sweeps/paper_figure
# The cluster's token: ~/.ray/auth_token, $RAY_AUTH_TOKEN or $RAY_AUTH_TOKEN_PATH (see README, "Running on a Ray cluster").
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
exec .venv/bin/rllib-office submit ${RAY_ADDRESS:+--address "$RAY_ADDRESS"} -- "$@"
