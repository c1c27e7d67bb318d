# A short offline_online_iql run from the smoke pretraining.
extends: offline_online_iql.yaml
name: offline_online_iql_smoke
init_from: results/pretrain_iql_smoke
online:
  real_days: 100
  learning_starts_days: 50
  eval_every_days: 50
  checkpoint_every_iterations: 5
