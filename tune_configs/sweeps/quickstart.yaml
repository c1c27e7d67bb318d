# The main job (rllib-office quickstart): the paper's two controllers on the paper's protocol,
# beside the suite's best black box (2,000 real days each) and its best controller, model-predictive
# with the pretrained prior and probes that swap two hours into an order no day showed (1,000 real
# days each), 3 seeds each, on officelearn-2021.
# Offline-Online SAC fine-tunes the paper's pretraining as the package ships it
# (rllib_office/pretrained/pretrain_sac: 15 epochs of pretrain_sac on the 768,000-day `paper`
# dataset, its weights as safetensors with their sha256 and the commands that made them;
# `rllib-office quickstart --pretrain` makes it again). Measured: docs/quickstart.md.
name: quickstart
description: >-
  Online SAC and Offline-Online SAC as the paper runs them, and Optuna's GP, 3 seeds x 2,000
  real days each; the model-predictive controller with the pretrained prior and swap probes, 3
  seeds x 1,000.
expect: >-
  Online SAC above TOU for all 2,000 days, near Flat (it explores on the real office; the paper:
  a data cost of about 8,000 days). Offline-Online SAC at the pretrained policy's level over its
  first 100 days (about $28,580/yr) and below TOU to the end on seeds 0-2 (the paper: a data cost
  of 0), near the oracle by day 2,000; on 5 seeds of the full protocol (docs/results/paper_figure)
  3 of 5 rose above TOU when fine-tuning started. GP below TOU within about 10-25 days in every
  seed. Model-predictive (prior, swaps) below TOU from day 1 in every seed (a data cost of 0) and
  the cheapest over the first 1,000 days in every seed, within 2% of the oracle by day 1,000.
experiments:
  - {config: online_sac, label: Online SAC}
  - config: offline_online_sac
    label: Offline-Online SAC
    overrides: {init_from: pretrain_sac, online: {real_days: 2000}}   # the shipped pretraining
  - {config: gp, label: GP}
  - {config: model_predictive_prior_probe_swap_only, label: "Model-predictive (prior, swaps)"}   # 1,000 real days
grid:
  seed: [0, 1, 2]
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
