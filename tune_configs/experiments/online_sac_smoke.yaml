# A minute-long Online SAC run: the same protocol, fewer days.
extends: online_sac.yaml
name: online_sac_smoke
online:
  real_days: 200
  learning_starts_days: 50
  eval_every_days: 50
  checkpoint_every_iterations: 5
