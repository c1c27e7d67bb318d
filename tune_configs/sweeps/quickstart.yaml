# The main job (rllib-office quickstart): Online against Offline-Online SAC, 3 seeds each,
# 3,000 real days, after a short pretraining on the quickstart dataset; about 5 minutes on
# 2 cores (measured: docs/quickstart.md).
# The same machinery as paper_figure, on a small budget.
name: quickstart
description: Online against Offline-Online SAC on small budgets, 3 seeds each.
expect: >-
  Online SAC above TOU throughout, near Flat (about $33,000-34,000/yr deployed by day 3,000):
  its exploration is paid for on the real office. Offline-Online SAC (balanced replay: 35% of
  each fine-tuning batch from the pretraining's dataset) at TOU's level from day 0 (about
  $28,700/yr over its first 100 days: the pretrained policy) and below TOU to the end (data cost
  0 on seeds 0-2), far below Online SAC every day, and falling toward the oracle (about
  $24,400/yr over its last 100 days; TOU $28,970, oracle $20,493). Without balanced replay its
  cost rose above TOU when fine-tuning started (data cost 460 to 1,706 days on the same seeds).
experiments:
  - {config: online_sac, label: Online SAC}
  # Balanced replay (online.offline_fraction): 35% of each fine-tuning batch comes from the
  # pretraining's dataset, so the critics keep seeing the whole action space the data covers
  # and the policy does not follow their errors off it (docs/quickstart.md measures 0.25-0.5).
  - {config: offline_online_sac, label: Offline-Online SAC, overrides: {online: {offline_fraction: 0.35}}}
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
