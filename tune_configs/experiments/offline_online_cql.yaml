# Offline-Online CQL: pretrain_cql's weights, then CQL (RLlib's, on the paper's SAC networks) online on the target office.
extends: offline_online_sac.yaml
name: offline_online_cql
description: >-
  CQL started from pretrain_cql's final weights, then fine-tuned on real days
  with offline_online_sac's schedule.
algorithm: cql
cql:                            # RLlib's CQLConfig defaults, but bc_iters (the dataset's behaviour is uniform random)
  min_q_weight: 5.0
  bc_iters: 0                   # RLlib: 20,000 minibatches cloning the behaviour first
  temperature: 1.0
  num_actions: 10
  deterministic_backup: true
init_from: results/pretrain_cql   # a finished pretrain_cql run folder (rllib-office train ... --out)
