# A few thousand rows shaped like `paper` (same scenario, responses, range, behaviour), made in
# seconds: for tests and for trying the offline pipeline end to end.
#   rllib-office dataset generate smoke      (into offline_data/smoke)
id: smoke
version: 1
description: >-
  3,000 random-behaviour days of the officelearn-2021 office's deterministic 2021 workers,
  1,000 per response type, multipliers uniform in [5, 15] per variant.
scenario: officelearn-2021
responses:                  # response type -> share of the transitions
  linear_2021: 1
  sinusoidal_2021: 1
  threshold_exp_2021: 1
randomize:                  # scenario parameter -> range, drawn once per environment variant
  multiplier: {distribution: uniform, low: 5.0, high: 15.0}
transitions: 3000
days_per_variant: 100       # 30 variants
variants_per_shard: 8       # 4 shards, one Ray task each
rows_per_file: 400          # 2 files per shard
format: parquet             # parquet | json (JSON lines)
shuffle: true               # interleave each shard's rows across its variants
behaviour: random           # random (uniform actions) | sac (a SAC run training in each variant)
seed: 0
