# offline_to_online sized for a 2-core machine (docs/offline_algorithms.md, "A measured run"):
# Offline-Online SAC from the shipped pretrain_sac (15 epochs) and from half an epoch of
# pretrain_sac, CQL and IQL from half an epoch of theirs, 3 seeds x 1,000 real days. The
# half-epoch pretrainings are in results/o2o_small/ (1,500 updates each):
#   rllib-office dataset generate paper
#   rllib-office train pretrain_cql --set pretrain.epochs=0.5 --set pretrain.checkpoint_every_epochs=0.5 --out results/o2o_small/pretrain_cql
#   (the same for pretrain_iql, pretrain_bc and pretrain_sac)
#   rllib-office sweep offline_to_online_small --out results/sweeps/offline_to_online_small
#   rllib-office report results/sweeps/offline_to_online_small
name: offline_to_online_small
description: >-
  offline_to_online on half-epoch pretrainings (and the shipped 15-epoch SAC), 3 seeds x 1,000
  real days.
expect: >-
  Each fine-tuning at its pretrained policy's level until its first update (day 256); the goal
  (one recipe with a data cost of 0 and no trailing window above TOU in every seed) needs the
  full offline_to_online, which this cannot show within 1% of the oracle by day 2,000.
experiments:
  - {config: offline_online_sac, label: Offline-Online SAC (shipped 15 epochs), overrides: {name: offline_online_sac_shipped, init_from: pretrain_sac}}
  - {config: offline_online_sac, label: Offline-Online SAC (0.5 epoch), overrides: {init_from: results/o2o_small/pretrain_sac}}
  - {config: offline_online_cql, label: Offline-Online CQL (0.5 epoch), overrides: {init_from: results/o2o_small/pretrain_cql}}
  - {config: offline_online_iql, label: Offline-Online IQL (0.5 epoch), overrides: {init_from: results/o2o_small/pretrain_iql}}
overrides:
  online: {real_days: 1000}
grid:
  seed: [0, 1, 2]
paper: offline_to_online
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
