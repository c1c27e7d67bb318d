#!/usr/bin/env bash
# Learning-curve benchmark of issue 4 (figures, not a test): Online SAC for its first 2000 real
# days and Offline-Online SAC for its first 500, 3 seeds each, on officelearn-2021.
# Needs a finished pretraining in results/pretrain_sac (rllib-office train
# tune_configs/experiments/pretrain_sac.yaml --out results/pretrain_sac). Prints a table.
#   bash scripts/bench_learning.sh [online|offline_online|all]
set -euo pipefail
cd "$(dirname "$0")/.."
what=${1:-all}
out=results/bench_learning
mkdir -p "$out"
for seed in 0 1 2; do
  if [ "$what" = all ] || [ "$what" = online ]; then
    .venv/bin/rllib-office train tune_configs/experiments/online_sac.yaml --out "$out/online_sac_s$seed" \
      --set seed=$seed --set online.real_days=2000 > "$out/online_sac_s$seed.log" 2>&1
  fi
  if [ "$what" = all ] || [ "$what" = offline_online ]; then
    .venv/bin/rllib-office train tune_configs/experiments/offline_online_sac.yaml --out "$out/offline_online_sac_s$seed" \
      --set seed=$seed --set online.real_days=500 --set init_from=results/pretrain_sac > "$out/offline_online_sac_s$seed.log" 2>&1
  fi
done
.venv/bin/python scripts/learning_table.py "$out"
