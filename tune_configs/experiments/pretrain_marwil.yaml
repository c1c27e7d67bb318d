# Offline pretraining with MARWIL (RLlib's advantage-weighted regression) on the 768,000-day simulated dataset: pretrain_sac's schedule.
extends: pretrain_sac.yaml
name: pretrain_marwil
description: MARWIL trained offline on tune_configs/datasets/paper.yaml's dataset.
algorithm: marwil
marwil:                         # RLlib's MARWILConfig defaults
  beta: 1.0
  vf_coeff: 1.0
  bc_logstd_coeff: 0.0
