# Offline pretraining: plain SAC on the 768,000-day simulated dataset, about 15 epochs.
extends: sac_protocol.yaml
name: pretrain_sac
kind: pretrain_sac
description: SAC trained offline on tune_configs/datasets/paper.yaml's dataset.
pretrain:
  dataset: paper   # offline_data/paper: rllib-office dataset generate paper (a sweep makes it if missing)
  epochs: 15
  updates_per_iteration: 100
  checkpoint_every_epochs: 1    # the ablation fine-tunes several of these
