# The main job (rllib-office quickstart): Online against Offline-Online SAC, 3 seeds each,
# 3,000 real days, after a short pretraining on the quickstart dataset; about 10 minutes on
# 2 quiet cores (estimated; 36.5 min measured with the load average near 30: docs/quickstart.md).
# The same machinery as paper_figure, on a small budget.
name: quickstart
description: Online against Offline-Online SAC on small budgets, 3 seeds each.
expect: >-
  Online SAC above TOU throughout, near Flat (about $33,000-34,000/yr deployed by day 3,000):
  its exploration is paid for on the real office. Offline-Online SAC at TOU's level from day 0
  (about $28,700/yr over its first 100 days: the pretrained policy), far below Online SAC every
  day, and falling toward the oracle (about $24,000/yr by day 3,000; TOU $28,970, oracle
  $20,493), after a rise above TOU when fine-tuning starts (days 250 to 500) that makes its data
  cost hundreds to a few thousand days rather than the paper's 0 (460, 1,562, 1,706 on seeds 0-2).
experiments:
  - {config: online_sac, label: Online SAC}
  - {config: offline_online_sac, label: Offline-Online SAC}
overrides:
  online:
    real_days: 3000
grid:
  seed: [0, 1, 2]
pretrain:
  experiment: pretrain_sac      # trained into OUT/pretrain
  overrides:
    name: pretrain_sac_quickstart
    sac:
      # SAC's temperature falls 10x faster than in pretrain_sac, so these 2,350 updates reach
      # the low temperature that pretrain_sac's 45,000 reach: the fine-tuned policy then
      # deploys near its pretrained actions instead of exploring as Online SAC does.
      alpha_lr: 3.0e-3
    pretrain:
      dataset: quickstart   # offline_data/quickstart, made by the sweep if missing
      epochs: 20
      updates_per_iteration: 50
      checkpoint_every_epochs: 5
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
