# Offline-Online Cal-QL: pretrain_cal_ql's weights, then Cal-QL online on the target office.
extends: offline_online_sac.yaml
name: offline_online_cal_ql
description: >-
  Cal-QL started from pretrain_cal_ql's final weights, then fine-tuned on real days
  with offline_online_sac's schedule.
algorithm: cal_ql
cql:                            # RLlib's CQLConfig defaults, but bc_iters (the dataset's behaviour is uniform random)
  min_q_weight: 5.0
  bc_iters: 0                   # RLlib: 20,000 minibatches cloning the behaviour first
  temperature: 1.0
  num_actions: 10
  deterministic_backup: true
init_from: results/pretrain_cal_ql   # a finished pretrain_cal_ql run folder (rllib-office train ... --out)
