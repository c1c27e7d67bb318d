# pretrain_ablation in minutes: 2 checkpoints of a smoke pretraining (in OUT/pretrain), one seed.
#   (the smoke dataset, offline_data/smoke, is made by the sweep if missing)
#   rllib-office sweep pretrain_ablation_smoke --out results/sweeps/pretrain_ablation_smoke
name: pretrain_ablation_smoke
description: pretrain_ablation on smoke budgets, 2 checkpoints x 1 seed.
experiments:
  - {config: offline_online_sac_smoke, label: Offline-Online SAC}
grid:
  seed: [0]
pretrain:
  experiment: pretrain_sac_smoke  # trained into OUT/pretrain
  checkpoints: 2
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
paper: pretrain_ablation
