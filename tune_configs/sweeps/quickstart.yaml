# The main job (rllib-office quickstart): Online against Offline-Online SAC, 3 seeds each,
# 3,000 real days, after a short pretraining on the quickstart dataset; about 10 minutes on
# 2 quiet cores. The same machinery as paper_figure, on a small budget.
name: quickstart
description: Online against Offline-Online SAC on small budgets, 3 seeds each.
expect: >-
  Offline-Online SAC below TOU from day 0 (data cost 0) and its cost falling toward the oracle;
  Online SAC above TOU (and above Flat) throughout: its exploration is paid for on the real office.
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
