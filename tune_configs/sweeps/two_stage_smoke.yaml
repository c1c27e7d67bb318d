# two_stage in minutes: the smoke experiments, one seed (2 trials).
#   rllib-office sweep two_stage_smoke --out results/sweeps/two_stage_smoke
name: two_stage_smoke
description: two_stage on smoke budgets, one seed.
experiments:
  - {config: online_sac_smoke, label: Online SAC}
  - {config: two_stage_dagger_sac_smoke, label: 2-Stage DAgger SAC}
grid:
  seed: [0]
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
