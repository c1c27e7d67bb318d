# offline_to_online_cal_ql_shipped with a fifth of its conservative weight (cql.min_q_weight 1.0
# for 5.0): Cal-QL from the shipped SAC's weights held every seed at the pretrained policy's
# cost for 2,000 days; this asks whether a lighter regularizer learns and still stays below TOU.
# Seeds 0, 3 and 4 (3 seeds, not 5): 3 and 4 are those on which Offline-Online SAC from the same
# weights rose above TOU (offline_to_online_shipped). Nothing to train first.
#   rllib-office sweep offline_to_online_cal_ql_weight --out results/sweeps/offline_to_online_cal_ql_weight
#   rllib-office report results/sweeps/offline_to_online_cal_ql_weight
name: offline_to_online_cal_ql_weight
description: >-
  Offline-Online Cal-QL from the shipped pretrain_sac with cql.min_q_weight 1.0, officelearn-2021,
  seeds 0, 3 and 4 x 2,000 real days.
expect: >-
  The goal of offline_to_online: a data cost of 0 and no trailing window above TOU in every seed,
  within 1% of the oracle by day 2,000, regret by day 1,000 below $23,614. With min_q_weight 5.0
  the policy stayed at $28,585/yr (offline_to_online_cal_ql_shipped).
experiments:
  - {config: offline_online_cal_ql, label: "Offline-Online Cal-QL (shipped pretrain_sac, min_q_weight 1)", overrides: {name: offline_online_cal_ql_shipped_q1, init_from: pretrain_sac, cql: {min_q_weight: 1.0}}}
overrides:
  online: {real_days: 2000}
grid:
  seed: [0, 3, 4]
paper: offline_to_online
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
