# blending_horizon in minutes: smoke DAgger with T = 10 and T = 25, one seed.
name: blending_horizon_smoke
description: blending_horizon on smoke budgets, one seed.
experiments:
  - {config: dagger_sac_smoke, label: DAgger SAC}
overrides:
  online:
    real_days: 300
grid:
  online.days_per_iteration: [10, 25]
  seed: [0]
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
