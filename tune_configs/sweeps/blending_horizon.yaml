# DAgger's blending horizon. Alg. 1 blends floor(M_i) x T planning days into iteration i's T real
# days, M_1 = 10, M_{i+1} = 0.99 M_i, so planning days stop after 229 blending iterations: at real
# day 1,000 + 229 T. T is not in the paper (this suite's default T = 10 ends blending at about
# real day 3,290); T = 25 blends until about day 6,725, with 2.5 times the planning days.
#   rllib-office sweep blending_horizon --out results/sweeps/blending_horizon
name: blending_horizon
description: DAgger and Offline-DAgger SAC with T = 10 and T = 25 real days per blending iteration.
experiments:
  - {config: dagger_sac, label: DAgger SAC}
  - {config: offline_dagger_sac, label: Offline-DAgger SAC}
overrides:
  online:
    real_days: 10000
grid:
  online.days_per_iteration: [10, 25]
  seed: [0, 1, 2, 3, 4]
pretrain:
  experiment: pretrain_sac
  run: results/pretrain_sac
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
