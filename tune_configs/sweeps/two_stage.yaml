# 2-Stage DAgger SAC against Online SAC: the same online start, DAgger mixing once the planning
# model exists (after 1000 real days); 5 seeds each. The paper (supplementary): it reaches a cost
# similar to TOU faster than Online SAC, and its costs spike at about 7,000 days.
#   rllib-office sweep two_stage --out results/sweeps/two_stage
name: two_stage
description: 2-Stage DAgger SAC against Online SAC, 5 seeds each.
experiments:
  - {config: online_sac, label: Online SAC}
  - {config: two_stage_dagger_sac, label: 2-Stage DAgger SAC}
overrides:
  online:
    real_days: 10000          # the paper's spike is at about 7,000 days
grid:
  seed: [0, 1, 2, 3, 4]
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
paper: two_stage
