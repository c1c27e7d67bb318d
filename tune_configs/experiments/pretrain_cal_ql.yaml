# Offline pretraining with Cal-QL (RLlib's CQL, its regularizer calibrated by the day's reward) on the 768,000-day dataset.
extends: pretrain_sac.yaml
name: pretrain_cal_ql
description: Cal-QL trained offline on tune_configs/datasets/paper.yaml's dataset.
algorithm: cal_ql
cql:                            # RLlib's CQLConfig defaults, but bc_iters (the dataset's behaviour is uniform random)
  min_q_weight: 5.0
  bc_iters: 0                   # RLlib: 20,000 minibatches cloning the behaviour first
  temperature: 1.0
  num_actions: 10
  deterministic_backup: true
