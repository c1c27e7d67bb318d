# Offline-Online TQC: pretrain_tqc's weights, then TQC (RLlib's truncated quantile critics) online on the target office.
extends: offline_online_sac.yaml
name: offline_online_tqc
description: >-
  TQC started from pretrain_tqc's final weights, then fine-tuned on real days
  with offline_online_sac's schedule.
algorithm: tqc
tqc:                            # RLlib's TQCConfig defaults
  n_quantiles: 25
  n_critics: 2
  top_quantiles_to_drop_per_net: 2
init_from: results/pretrain_tqc   # a finished pretrain_tqc run folder (rllib-office train ... --out)
