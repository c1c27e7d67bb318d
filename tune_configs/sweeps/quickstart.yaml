# The main job (rllib-office quickstart): the paper's two controllers on the paper's protocol,
# beside the suite's best black box, 3 seeds each, 2,000 real days each, on officelearn-2021.
# Offline-Online SAC fine-tunes the paper's pretraining as the package ships it
# (rllib_office/pretrained/pretrain_sac: 15 epochs of pretrain_sac on the 768,000-day `paper`
# dataset, its weights as safetensors with their sha256 and the commands that made them;
# `rllib-office quickstart --pretrain` makes it again). Measured: docs/quickstart.md.
name: quickstart
description: >-
  Online SAC and Offline-Online SAC as the paper runs them, and Optuna's GP, 3 seeds x 2,000
  real days each.
expect: >-
  Online SAC above TOU for all 2,000 days, near Flat (it explores on the real office; the paper:
  a data cost of about 8,000 days). Offline-Online SAC at TOU's level over its first 100 days
  (the pretrained policy) and below TOU by the end, but not in every seed from the start: where
  fine-tuning begins, the critic fit to the dataset's simulated offices meets real days and the
  deployed cost can rise above TOU for hundreds of days (the paper: a data cost of 0). GP below
  TOU within about 50-100 days in every seed and the cheapest over the first 1,000 days.
experiments:
  - {config: online_sac, label: Online SAC}
  - config: offline_online_sac
    label: Offline-Online SAC
    overrides: {init_from: pretrain_sac, online: {real_days: 2000}}   # the shipped pretraining
  - {config: gp, label: GP}
grid:
  seed: [0, 1, 2]
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
