# The README's main job (rllib-office quickstart): Online against Offline-Online SAC, 2 seeds
# each, 4000 real days, after a short pretraining on the quickstart dataset; about 10 minutes
# on 2 cores. The same machinery as paper_figure, on a small budget.
name: quickstart
description: Online against Offline-Online SAC on small budgets, 2 seeds each.
experiments:
  - {config: online_sac, label: Online SAC}
  - {config: offline_online_sac, label: Offline-Online SAC}
overrides:
  online:
    real_days: 4000
grid:
  seed: [0, 1]
pretrain:
  experiment: pretrain_sac      # trained into OUT/pretrain
  overrides:
    name: pretrain_sac_quickstart
    pretrain:
      dataset: quickstart   # offline_data/quickstart, made by the sweep if missing
      epochs: 10
      updates_per_iteration: 50
      checkpoint_every_epochs: 2
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
