# The smoke dataset with the `sac` behaviour: each variant's days are the actions of a SAC run
# training in that variant, as the original work recorded its pretraining data.
#   rllib-office dataset generate smoke_sac      (into offline_data/smoke_sac)
extends: smoke.yaml
id: smoke_sac
description: >-
  600 days of SAC runs training in 6 variants of the officelearn-2021 office's deterministic
  2021 workers (2 per response type), multipliers uniform in [5, 15].
transitions: 600
days_per_variant: 100
variants_per_shard: 3
rows_per_file: 300
behaviour:
  name: sac
  options:
    experiment: online_sac.yaml     # its SAC protocol; the variant is the office
    updates_per_day: 1.0
    learning_starts_days: 50
    days_per_iteration: 10
