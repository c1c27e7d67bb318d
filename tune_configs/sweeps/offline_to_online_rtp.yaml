# offline_to_online's best two recipes on the real-time-price office: each fine-tuned from its
# algorithm's pretraining on the rtp dataset (one price profile per variant), officelearn-2021-rtp,
# 5 seeds x 2,000 real days, policies evaluated on 20 days (20 profiles), as future_work_rtp.
# The fine-tunings start from results/pretrain_{sac,cql}_rtp (train them first; a missing one
# fails in one line before Ray starts).
#   rllib-office dataset generate rtp
#   rllib-office train pretrain_sac_rtp --out results/pretrain_sac_rtp   # and pretrain_cql_rtp
#   rllib-office sweep offline_to_online_rtp --out results/sweeps/offline_to_online_rtp
#   rllib-office report results/sweeps/offline_to_online_rtp
name: offline_to_online_rtp
description: >-
  Offline-Online SAC and CQL fine-tuned from their rtp-dataset pretrainings on
  officelearn-2021-rtp, 5 seeds x 2,000 real days.
expect: >-
  The goal as on officelearn-2021: a data cost of 0 and no trailing window above TOU in every
  seed, within 1% of the oracle by day 2,000.
experiments:
  - {config: offline_online_sac, label: Offline-Online SAC, overrides: {init_from: results/pretrain_sac_rtp}}
  - {config: offline_online_cql, label: Offline-Online CQL, overrides: {init_from: results/pretrain_cql_rtp}}
overrides:
  scenario: officelearn-2021-rtp
  online: {real_days: 2000, eval_days: 20}
grid:
  seed: [0, 1, 2, 3, 4]
paper: harder_offices          # the paper reports no figure on this office
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
