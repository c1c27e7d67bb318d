# The quickstart's dataset: 30,000 random-behaviour days (smoke's shape, ten times the rows),
# made in seconds, enough for a pretraining that beats TOU from the first real day.
#   rllib-office dataset generate quickstart      (into offline_data/quickstart)
extends: smoke.yaml
id: quickstart
description: >-
  30,000 random-behaviour days of the officelearn-2021 office's deterministic 2021 workers,
  10,000 per response type, multipliers uniform in [5, 15] per variant.
transitions: 30000
days_per_variant: 500       # 60 variants
variants_per_shard: 15      # 4 shards, one Ray task each
rows_per_file: 7500         # 1 file per shard
