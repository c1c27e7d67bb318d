# A short pretrain_cql on the smoke dataset.
extends: pretrain_cql.yaml
name: pretrain_cql_smoke
pretrain:
  dataset: smoke   # offline_data/smoke: rllib-office dataset generate smoke (a sweep makes it if missing)
  epochs: 2
  updates_per_iteration: 20
  checkpoint_every_epochs: 1
