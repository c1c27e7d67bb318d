# Offline-to-online: each offline pretraining fine-tuned online by its own algorithm, on
# officelearn-2021, 5 seeds x 2,000 real days (docs/offline_algorithms.md, "offline_to_online").
# Each fine-tuning starts from its experiment's `init_from`: the shipped pretrain_sac bundle for
# SAC, and a finished run folder of the pretraining of the same algorithm for the others
# (results/pretrain_{cql,cal_ql,tqc,iql}: train them first; a missing one fails in one line
# before Ray starts). BC learns offline only: its pretrained policy is in the side-by-side table of
# the docs, from its own run's evaluation. The report adds, per seed, the dip (score.dip_days).
#   rllib-office dataset generate paper
#   rllib-office train pretrain_cql --out results/pretrain_cql      # and cal_ql, tqc, iql, bc
#   rllib-office sweep offline_to_online --out results/sweeps/offline_to_online
#   rllib-office report results/sweeps/offline_to_online
name: offline_to_online
description: >-
  Offline-Online SAC, CQL, Cal-QL, TQC and IQL, each fine-tuned from its own algorithm's
  pretraining on the paper dataset, 5 seeds x 2,000 real days.
expect: >-
  Each fine-tuning at its pretrained policy's level over its first 100 days; the goal
  (offline-to-online without the dip) is one recipe with a data cost of 0 and no trailing window
  above TOU in every seed, within 1% of the oracle by day 2,000. Offline-Online SAC rose above
  TOU when fine-tuning started in 3 of 5 seeds of docs/results/paper_figure.
experiments:
  - {config: offline_online_sac, label: Offline-Online SAC, overrides: {init_from: pretrain_sac}}   # the shipped pretraining
  - {config: offline_online_cql, label: Offline-Online CQL}
  - {config: offline_online_cal_ql, label: Offline-Online Cal-QL}
  - {config: offline_online_tqc, label: Offline-Online TQC}
  - {config: offline_online_iql, label: Offline-Online IQL}
overrides:
  online: {real_days: 2000}
grid:
  seed: [0, 1, 2, 3, 4]
paper: offline_to_online       # the paper reports no figure for these algorithms
max_concurrent_trials: 2      # one trial per core on this machine; raise it on a cluster
resources_per_trial: {cpu: 1}
