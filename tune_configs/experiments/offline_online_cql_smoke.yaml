# A short offline_online_cql run from the smoke pretraining.
extends: offline_online_cql.yaml
name: offline_online_cql_smoke
init_from: results/pretrain_cql_smoke
online:
  real_days: 100
  learning_starts_days: 50
  eval_every_days: 50
  checkpoint_every_iterations: 5
