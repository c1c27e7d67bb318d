#!/usr/bin/env bash
# Learning benchmark of issue 5 (figures, not a test): the first 2000 real days of DAgger SAC,
# Offline-DAgger SAC and 2-Stage DAgger SAC (the planning model's 1000 days included), seeds 0-2,
# on officelearn-2021, one run after another, then the table against Online SAC
# (results/bench_learning, scripts/bench_learning.sh online), TOU and the oracle.
# Offline-DAgger needs a finished pretraining in results/pretrain_sac (see bench_learning.sh).
# A run whose summary.json exists is not run again, so the script resumes where it stopped.
#   bash scripts/bench_dagger.sh [VARIANT ...]   (default: all three; about 6-10 min a run on 2 cores)
set -euo pipefail
cd "$(dirname "$0")/.."
out=results/bench_dagger
mkdir -p "$out"
variants=("$@")
[ ${#variants[@]} -eq 0 ] && variants=(dagger_sac offline_dagger_sac two_stage_dagger_sac)
for variant in "${variants[@]}"; do
  for seed in 0 1 2; do
    run="$out/${variant}_s$seed"
    [ -f "$run/summary.json" ] && continue
    .venv/bin/rllib-office train "tune_configs/experiments/$variant.yaml" --out "$run" \
      --set seed=$seed --set online.real_days=2000 > "$run.log" 2>&1
  done
done
.venv/bin/python scripts/learning_table.py --days 2000 results/bench_learning "$out"
