# Offline-Online SAC: the pretrained RLModule's weights, then online SAC on the target office.
extends: online_sac.yaml
name: offline_online_sac
kind: offline_online_sac
description: >-
  Online SAC started from pretrain_sac's final weights and its temperature alpha (carried over,
  as the old RLlib stack kept log_alpha in the model); the optimizers start fresh.
init_from: results/pretrain_sac   # a finished pretrain run folder (rllib-office train ... --out)
online:
  real_days: 500
