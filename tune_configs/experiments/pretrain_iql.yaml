# Offline pretraining with IQL (RLlib's) on the 768,000-day simulated dataset: pretrain_sac's schedule.
extends: pretrain_sac.yaml
name: pretrain_iql
description: IQL trained offline on tune_configs/datasets/paper.yaml's dataset.
algorithm: iql
iql:                            # RLlib's IQLConfig defaults
  beta: 0.1
  expectile: 0.8
  value_lr: 3.0e-4
