# A minute-long pretraining on the smoke dataset.
extends: pretrain_sac.yaml
name: pretrain_sac_smoke
pretrain:
  dataset: offline_data/smoke   # rllib-office dataset generate tune_configs/datasets/smoke.yaml --out offline_data/smoke
  epochs: 2
  updates_per_iteration: 20
  checkpoint_every_epochs: 1
