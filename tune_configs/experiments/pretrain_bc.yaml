# Offline pretraining with BC (RLlib's behaviour cloning) on the 768,000-day simulated dataset: pretrain_sac's schedule.
extends: pretrain_sac.yaml
name: pretrain_bc
description: BC trained offline on tune_configs/datasets/paper.yaml's dataset.
algorithm: bc
bc:                             # RLlib's BCConfig default
  bc_logstd_coeff: 0.0
