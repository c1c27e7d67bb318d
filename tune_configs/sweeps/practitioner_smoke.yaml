# practitioner in minutes: the smoke experiments, one seed, a smoke pretraining in OUT/pretrain.
#   rllib-office dataset generate smoke --out offline_data/smoke
#   rllib-office sweep practitioner_smoke --out results/sweeps/practitioner_smoke
#   rllib-office report results/sweeps/practitioner_smoke
name: practitioner_smoke
description: practitioner's six controllers on smoke budgets, one seed.
experiments:
  - {config: online_sac_smoke, label: Online SAC}
  - {config: offline_online_sac_smoke, label: Offline-Online SAC, overrides: {online: {real_days: 200}}}
  - {config: cmaes_smoke, label: CMA-ES, overrides: {blackbox: {real_days: 200}}}
  - {config: tpe_smoke, label: TPE, overrides: {blackbox: {real_days: 200}}}
  - {config: gp_smoke, label: GP}
  - {config: random_search_smoke, label: random search, overrides: {blackbox: {real_days: 200}}}
grid:
  seed: [0]
pretrain:
  experiment: pretrain_sac_smoke  # trained into OUT/pretrain
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
