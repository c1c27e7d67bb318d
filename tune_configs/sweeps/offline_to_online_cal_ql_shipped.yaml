# Cal-QL fine-tuned from the shipped SAC pretraining: RLlib's CQL with the Cal-QL clip
# (offline_online_cal_ql.yaml), its networks started from rllib_office/pretrained/pretrain_sac (SAC's
# networks, so the weights load), officelearn-2021, 5 seeds x 2,000 real days: whether a
# conservative critic keeps Offline-Online SAC's late rises above TOU away
# (docs/offline_algorithms.md, "From the shipped pretrainings"). Nothing to train first.
#   rllib-office sweep offline_to_online_cal_ql_shipped --out results/sweeps/offline_to_online_cal_ql_shipped
#   rllib-office report results/sweeps/offline_to_online_cal_ql_shipped
name: offline_to_online_cal_ql_shipped
description: >-
  Offline-Online Cal-QL started from the shipped pretrain_sac's weights, officelearn-2021, 5 seeds x
  2,000 real days.
expect: >-
  The goal of offline_to_online: a data cost of 0 and no trailing window above TOU in every seed,
  within 1% of the oracle by day 2,000, regret by day 1,000 below $23,614 (future_work's
  Offline-Online SAC). Offline-Online SAC from the same weights rose above TOU after day 1,000 in
  2 of 5 seeds (offline_to_online_shipped).
experiments:
  - {config: offline_online_cal_ql, label: Offline-Online Cal-QL (shipped pretrain_sac), overrides: {name: offline_online_cal_ql_shipped, init_from: pretrain_sac}}
overrides:
  online: {real_days: 2000}
grid:
  seed: [0, 1, 2, 3, 4]
paper: offline_to_online
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
