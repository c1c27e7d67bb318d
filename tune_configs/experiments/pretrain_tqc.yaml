# Offline pretraining with TQC (RLlib's truncated quantile critics) on the 768,000-day simulated dataset: pretrain_sac's schedule.
extends: pretrain_sac.yaml
name: pretrain_tqc
description: TQC trained offline on tune_configs/datasets/paper.yaml's dataset.
algorithm: tqc
tqc:                            # RLlib's TQCConfig defaults
  n_quantiles: 25
  n_critics: 2
  top_quantiles_to_drop_per_net: 2
