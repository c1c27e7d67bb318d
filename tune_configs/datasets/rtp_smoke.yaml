# A few thousand rows shaped like `rtp` (same scenario, responses, ranges, behaviour), made in
# seconds: for tests and for the harder_offices_smoke sweep's pretraining.
#   rllib-office dataset generate rtp_smoke --out offline_data/rtp_smoke
extends: rtp.yaml
id: rtp_smoke
description: >-
  3,000 random-behaviour days of the officelearn-2021-rtp office's deterministic 2021 workers,
  1,000 per response type, multiplier uniform in [5, 15] and one price profile per variant.
transitions: 3000
days_per_variant: 50        # 60 variants (and price profiles)
variants_per_shard: 15      # 4 shards, one Ray task each
rows_per_file: 400          # 2 files per shard
