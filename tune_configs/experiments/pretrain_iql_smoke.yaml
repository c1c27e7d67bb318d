# A short pretrain_iql on the smoke dataset.
extends: pretrain_iql.yaml
name: pretrain_iql_smoke
pretrain:
  dataset: smoke   # offline_data/smoke: rllib-office dataset generate smoke (a sweep makes it if missing)
  epochs: 2
  updates_per_iteration: 20
  checkpoint_every_epochs: 1
