# The pretraining ablation: Offline-Online SAC fine-tuned from 5 checkpoints evenly spaced along
# pretrain_sac (about 15 epochs, a checkpoint each), 5 seeds each. The paper: "even a small amount
# of pretraining" converges "to around $20500" a year far quicker than Online SAC, and checkpoint
# 200 needed about twice the data of checkpoint 400. 5,000 real days: this suite's Offline-Online
# SAC from the final checkpoint converged between day 2,000 and day 5,000 in paper_figure, so a
# shorter run would stop earlier checkpoints before convergence and hide the two-fold difference.
#   rllib-office sweep pretrain_ablation --out results/sweeps/pretrain_ablation
name: pretrain_ablation
description: Offline-Online SAC from 5 points of pretraining, 5 seeds each.
experiments:
  - {config: offline_online_sac, label: Offline-Online SAC}
overrides:
  online:
    real_days: 5000
grid:
  seed: [0, 1, 2, 3, 4]
pretrain:
  experiment: pretrain_sac
  run: results/pretrain_sac
  checkpoints: 5              # a dimension of the grid: 5 checkpoints x 5 seeds = 25 trials
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
paper: pretrain_ablation
