# Offline pretraining with CQL (RLlib's, on the paper's SAC networks) on the 768,000-day simulated dataset: pretrain_sac's schedule.
extends: pretrain_sac.yaml
name: pretrain_cql
description: CQL trained offline on tune_configs/datasets/paper.yaml's dataset.
algorithm: cql
cql:                            # RLlib's CQLConfig defaults, but bc_iters (the dataset's behaviour is uniform random)
  min_q_weight: 5.0
  bc_iters: 0                   # RLlib: 20,000 minibatches cloning the behaviour first
  temperature: 1.0
  num_actions: 10
  deterministic_backup: true
