# paper_figure in minutes: the smoke experiments, one seed, a smoke pretraining in OUT/pretrain.
#   (the smoke dataset, offline_data/smoke, is made by the sweep if missing)
#   rllib-office sweep paper_figure_smoke --out results/sweeps/paper_figure_smoke
name: paper_figure_smoke
description: paper_figure's four controllers on smoke budgets, one seed.
experiments:
  - {config: online_sac_smoke, label: Online SAC}
  - {config: offline_online_sac_smoke, label: Offline-Online SAC}
  - {config: dagger_sac_smoke, label: DAgger SAC}
  - {config: offline_dagger_sac_smoke, label: Offline-DAgger SAC}
grid:
  seed: [0]
pretrain:
  experiment: pretrain_sac_smoke  # trained into OUT/pretrain
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
