# The paper's pretraining data with real-time prices: the deterministic 2021 workers (linear,
# sinusoidal, threshold_exp; multiplier uniform in [5, 15] per variant) as in `paper`, but each
# environment variant has a price profile of its own, drawn from officelearn-2021-rtp's ranges
# (a 3-hour peak at hour 3-6, off-peak 0.08-0.13, peak 0.30-0.50 $/kWh), so pretraining sees
# varied contexts: 7,680 variants, 7,680 profiles.
#   rllib-office dataset generate rtp --out offline_data/rtp
id: rtp
version: 1
description: >-
  768,000 random-behaviour days of the officelearn-2021-rtp office's deterministic 2021 workers
  (linear, sinusoidal, threshold_exp; 256,000 each), multiplier uniform in [5, 15] and one price
  profile per variant.
scenario: officelearn-2021-rtp
responses:                  # response type -> share of the transitions
  linear_2021: 1
  sinusoidal_2021: 1
  threshold_exp_2021: 1
randomize:                  # scenario parameter -> range, drawn once per environment variant
  multiplier: {distribution: uniform, low: 5.0, high: 15.0}
tariff_per_variant: true    # each variant: one profile drawn from the scenario's `tariffs` ranges
transitions: 768000
days_per_variant: 100       # 7,680 variants (and price profiles), 2,560 per response type
variants_per_shard: 320     # 24 shards, one Ray task each
rows_per_file: 32000        # one file per shard, about 7 MB
format: parquet             # parquet | json (JSON lines)
shuffle: true               # interleave each shard's rows across its variants
behaviour: random           # random (uniform actions) | sac (a SAC run training in each variant)
seed: 0
