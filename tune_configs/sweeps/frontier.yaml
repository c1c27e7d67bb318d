# The frontier (issue 25): every office x 5 seeds x 1,000 real days, the day-planning controllers
# beside the black-box ones, with no pretraining run (each learns from its own days; the prior arm
# starts from the shipped pretrained SAC, rllib_office/pretrained/pretrain_sac).
#   rllib-office sweep frontier --out results/sweeps/frontier
#   rllib-office report results/sweeps/frontier
# 4 offices x 5 seeds x 9 controllers = 180 trials of 1,000 days (frontier_small.yaml: the arms that fit
# a 2-core machine). The pretrained arms (offline_reverse_dagger_sac_screened.yaml,
# Offline-Online SAC) and CMA-ES per price profile (rtp only) need a pretraining per office and
# run in their office's own sweeps (practitioner, future_work_rtp).
name: frontier
description: composite_bo, model_predictive, model_predictive_prior, model_predictive_prior_probe, model_predictive_prior_probe_redraw, model_predictive_prior_probe_swap and best.yaml (swaps only) beside Optuna's GP and CMA-ES on every office, 5 seeds, 1,000 real days.
experiments:
  - {config: composite_bo, label: "composite BO (qUCB, screened)"}
  - {config: model_predictive, label: "model-predictive (Thompson)"}
  - {config: model_predictive_prior, label: "model-predictive, pretrained prior"}
  - {config: model_predictive_prior_probe, label: "model-predictive, prior, rank members, probes"}
  - {config: model_predictive_prior_probe_redraw, label: "model-predictive, prior, probes and redraws, refit on surprise"}
  - {config: model_predictive_prior_probe_swap, label: "model-predictive, prior, probes and swaps, refit on surprise"}
  - {config: best, label: "best: model-predictive, prior, swaps only, refit on surprise"}
  - {config: gp, label: GP, overrides: {blackbox: {real_days: 1000}}}
  - {config: cmaes, label: CMA-ES, overrides: {blackbox: {real_days: 1000}}}
grid:
  scenario: [officelearn-2021, officelearn-2021-noisy, mixed-office, officelearn-2021-rtp]
  seed: [0, 1, 2, 3, 4]
max_concurrent_trials: 2      # one trial per core on this machine; 16 on a 16-core node
resources_per_trial: {cpu: 1}
