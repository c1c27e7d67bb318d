# future_work in minutes: the smoke experiments, one seed, a smoke pretraining in OUT/pretrain.
#   rllib-office sweep future_work_smoke --out results/sweeps/future_work_smoke
name: future_work_smoke
description: future_work's Reverse DAgger controllers beside Online SAC on smoke budgets, one seed.
experiments:
  - {config: online_sac_smoke, label: Online SAC}
  - {config: reverse_dagger_sac_smoke, label: Reverse DAgger SAC}
  - {config: offline_reverse_dagger_sac_smoke, label: Offline-Reverse-DAgger SAC}
grid:
  seed: [0]
pretrain:
  experiment: pretrain_sac_smoke  # trained into OUT/pretrain
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
