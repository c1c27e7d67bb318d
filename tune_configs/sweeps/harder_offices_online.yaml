# The harder offices without pretraining: Online SAC and CMA-ES (one points vector a day, the
# practitioner's baseline) on the noisy, mixed and real-time-price offices. Offline-Online SAC
# is in harder_offices.yaml (it needs pretrain_sac_rtp's 768,000-day rtp dataset and pretraining).
#   rllib-office sweep harder_offices_online --out results/sweeps/harder_offices_online
name: harder_offices_online
description: Online SAC and CMA-ES on the noisy, mixed and real-time-price offices, 5 seeds, 4,000 real days.
experiments:
  - {config: online_sac, label: Online SAC, overrides: {online: {real_days: 4000, eval_days: 20}}}
  - {config: cmaes, label: CMA-ES, overrides: {blackbox: {real_days: 4000, eval_days: 20}}}
grid:
  scenario: [officelearn-2021-noisy, mixed-office, officelearn-2021-rtp]
  seed: [0, 1, 2, 3, 4]
paper: harder_offices          # the paper reports no figure on these offices
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
