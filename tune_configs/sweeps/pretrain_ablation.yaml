# The pretraining ablation: Offline-Online SAC fine-tuned from 5 checkpoints evenly spaced along
# pretrain_sac (about 15 epochs, a checkpoint each), 5 seeds each. The paper: checkpoints 50 to
# 600 all converge near $20,900 a year within about 1400 days.
#   rllib-office sweep pretrain_ablation --out results/sweeps/pretrain_ablation
name: pretrain_ablation
description: Offline-Online SAC from 5 points of pretraining, 5 seeds each.
experiments:
  - {config: offline_online_sac, label: Offline-Online SAC}
overrides:
  online:
    real_days: 2000
grid:
  seed: [0, 1, 2, 3, 4]
pretrain:
  experiment: pretrain_sac
  run: results/pretrain_sac
  checkpoints: 5              # a dimension of the grid: 5 checkpoints x 5 seeds = 25 trials
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
paper: pretrain_ablation
