# A minute-long Offline-Online SAC run from the smoke pretraining.
extends: offline_online_sac.yaml
name: offline_online_sac_smoke
init_from: results/pretrain_sac_smoke
online:
  real_days: 100
  learning_starts_days: 50
  eval_every_days: 50
  checkpoint_every_iterations: 5
