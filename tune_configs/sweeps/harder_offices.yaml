# The harder offices (docs/offices.md): Online and Offline-Online SAC on each of
# officelearn-2021-noisy, mixed-office and officelearn-2021-rtp, 5 seeds each (30 trials).
# Offline-Online fine-tunes pretrain_sac_rtp (the deterministic-worker dataset with a price profile
# per variant, so its policy has seen varied prices): results/pretrain_sac_rtp when finished,
# else trained there first. The report gives a table (and figures) per office.
#   rllib-office dataset generate rtp --out offline_data/rtp
#   rllib-office sweep harder_offices --out results/sweeps/harder_offices
#   rllib-office report results/sweeps/harder_offices
name: harder_offices
description: Online and Offline-Online SAC on the noisy, mixed and real-time-price offices, 5 seeds each.
experiments:
  - {config: online_sac, label: Online SAC}
  - {config: offline_online_sac, label: Offline-Online SAC}
overrides:
  online:
    real_days: 4000           # both controllers, each office
    eval_days: 20             # noisy days and 20 price profiles: one day no longer tells a policy's cost
grid:
  scenario: [officelearn-2021-noisy, mixed-office, officelearn-2021-rtp]
  seed: [0, 1, 2, 3, 4]
pretrain:
  experiment: pretrain_sac_rtp
  run: results/pretrain_sac_rtp
paper: harder_offices          # no such section in paper_reported.yaml: the paper reports no figure here
max_concurrent_trials: 2      # one trial per core on this machine; raise it on a cluster
resources_per_trial: {cpu: 1}
