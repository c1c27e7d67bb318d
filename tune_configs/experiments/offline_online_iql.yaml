# Offline-Online IQL: pretrain_iql's weights, then IQL (RLlib's) online on the target office.
extends: offline_online_sac.yaml
name: offline_online_iql
description: >-
  IQL started from pretrain_iql's final weights, then fine-tuned on real days
  with offline_online_sac's schedule.
algorithm: iql
iql:                            # RLlib's IQLConfig defaults
  beta: 0.1
  expectile: 0.8
  value_lr: 3.0e-4
init_from: results/pretrain_iql   # a finished pretrain_iql run folder (rllib-office train ... --out)
