# harder_offices in minutes: the smoke experiments on each office, one seed, a smoke pretraining
# on the rtp_smoke dataset in OUT/pretrain.
#   rllib-office dataset generate rtp_smoke --out offline_data/rtp_smoke
#   rllib-office sweep harder_offices_smoke --out results/sweeps/harder_offices_smoke
#   rllib-office report results/sweeps/harder_offices_smoke
name: harder_offices_smoke
description: harder_offices' two controllers on smoke budgets, one seed per office.
experiments:
  - {config: online_sac_smoke, label: Online SAC}
  - {config: offline_online_sac_smoke, label: Offline-Online SAC}
overrides:
  online:
    eval_days: 5
grid:
  scenario: [officelearn-2021-noisy, mixed-office, officelearn-2021-rtp]
  seed: [0]
pretrain:
  experiment: pretrain_sac_rtp_smoke  # trained into OUT/pretrain
paper: harder_offices          # no such section in paper_reported.yaml: the paper reports no figure here
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
