# The paper's pretraining data: 768,000 simulated days, 256,000 from each deterministic response
# type, each environment variant with its own multiplier drawn around the published 10.
# Source: the officelearn-2021 scenario, whose target ("real") office is its curtail_shift_2021
# workers; the dataset uses the scenario's deterministic 2021 workers instead.
#   rllib-office dataset generate paper      (into offline_data/paper)
id: paper
version: 1
description: >-
  768,000 random-behaviour days of the officelearn-2021 office's deterministic 2021 workers
  (linear, sinusoidal, threshold_exp; 256,000 each), multiplier uniform in [5, 15] per variant.
scenario: officelearn-2021
responses:                  # response type -> share of the transitions
  linear_2021: 1
  sinusoidal_2021: 1
  threshold_exp_2021: 1
randomize:                  # scenario parameter -> range, drawn once per environment variant
  multiplier: {distribution: uniform, low: 5.0, high: 15.0}
transitions: 768000
days_per_variant: 1000      # 768 variants, 256 per response type
variants_per_shard: 32      # 24 shards, one Ray task each
rows_per_file: 32000        # one file per shard, about 7 MB
format: parquet             # parquet | json (JSON lines)
shuffle: true               # interleave each shard's rows across its variants
behaviour: random           # random (uniform actions) | sac (a SAC run training in each variant)
seed: 0
