#!/usr/bin/env bash
# Learning benchmark of issue 5 (figures, not a test): DAgger SAC's first 2000 real days (the
# planning model's 1000 TOU days included), seeds 0-2, on officelearn-2021, one after another.
#   bash scripts/bench_dagger.sh [OUT]      (default results/bench_dagger; about 10 min a seed on 2 busy cores)
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:-results/bench_dagger}
mkdir -p "$out"
for seed in 0 1 2; do
  .venv/bin/rllib-office train tune_configs/experiments/dagger_sac.yaml --out "$out/dagger_sac_s$seed" \
    --set seed=$seed --set online.real_days=2000 > "$out/dagger_sac_s$seed.log" 2>&1
done
for seed in 0 1 2; do
  .venv/bin/python -c "import json, sys; s = json.load(open(sys.argv[1])); \
print(sys.argv[1], {k: s.get(k) for k in ('real_days', 'planning_days', 'data_cost_days', 'final_usd_per_day')})" \
    "$out/dagger_sac_s$seed/summary.json"
done
