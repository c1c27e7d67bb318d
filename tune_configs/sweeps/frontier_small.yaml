# The frontier (issue 25) as far as a 2-core machine takes it in about an hour: the suite's best
# day-planning controller (model-predictive with the pretrained prior, probes and swaps) beside
# Optuna's GP and CMA-ES on every office, and CMA-ES per price profile on the real-time-price
# office; 3 seeds x 1,000 real days (about 42 minutes here). The rtp arm's prior is the SAC
# pretrained on the rtp dataset (rllib_office/pretrained/pretrain_sac_rtp), so each office is its
# own entry (a grid cannot pick a prior per office). frontier.yaml is the whole frontier
# (composite BO and every model-predictive variant, 180 trials; composite BO takes about 26 s a day
# here, so it is for a bigger node).
#   rllib-office sweep frontier_small --out results/sweeps/frontier_small --num-cpus 2
#   rllib-office report results/sweeps/frontier_small
name: frontier_small
description: model-predictive (prior, probes, swaps) beside GP and CMA-ES on every office, and CMA-ES per price profile on rtp, 3 seeds, 1,000 real days.
expect: >-
  Model-predictive below TOU from day 1 on officelearn-2021 (a data cost of 0) with the least regret
  by day 1,000; GP and CMA-ES pay 40-150 days before they beat TOU on every office.
experiments:
  - config: model_predictive_prior_probe_swap
    label: model-predictive (prior, probes, swaps)
    overrides: {name: mpc_ol2021, scenario: officelearn-2021}
  - config: model_predictive_prior_probe_swap
    label: model-predictive (prior, probes, swaps)
    overrides:   # a noisy day's bill is often $10 off its mean: no refit on surprise (docs/method.md)
      name: mpc_noisy
      scenario: officelearn-2021-noisy
      model_predictive: {eval_days: 20, refit_on_surprise_usd: null}
  - config: model_predictive_prior_probe_swap
    label: model-predictive (prior, probes, swaps)
    overrides: {name: mpc_mixed, scenario: mixed-office, model_predictive: {eval_days: 20}}
  - config: model_predictive_prior_probe_swap
    label: model-predictive (prior, probes, swaps)
    overrides:
      name: mpc_rtp
      scenario: officelearn-2021-rtp
      model_predictive: {prior: pretrain_sac_rtp, eval_days: 20}
  - {config: gp, label: GP, overrides: {name: gp_ol2021, scenario: officelearn-2021, blackbox: {real_days: 1000}}}
  - config: gp
    label: GP
    overrides:
      name: gp_noisy
      scenario: officelearn-2021-noisy
      gp: {deterministic_objective: false}
      blackbox: {real_days: 1000, eval_days: 20}
  - {config: gp, label: GP, overrides: {name: gp_mixed, scenario: mixed-office, blackbox: {real_days: 1000, eval_days: 20}}}
  - {config: gp, label: GP, overrides: {name: gp_rtp, scenario: officelearn-2021-rtp, blackbox: {real_days: 1000, eval_days: 20}}}
  - {config: cmaes, label: CMA-ES, overrides: {name: cmaes_ol2021, scenario: officelearn-2021, blackbox: {real_days: 1000}}}
  - {config: cmaes, label: CMA-ES, overrides: {name: cmaes_noisy, scenario: officelearn-2021-noisy, blackbox: {real_days: 1000, eval_days: 20}}}
  - {config: cmaes, label: CMA-ES, overrides: {name: cmaes_mixed, scenario: mixed-office, blackbox: {real_days: 1000, eval_days: 20}}}
  - {config: cmaes, label: CMA-ES, overrides: {name: cmaes_rtp, scenario: officelearn-2021-rtp, blackbox: {real_days: 1000, eval_days: 20}}}
  - config: cmaes
    label: CMA-ES per price profile
    overrides:
      name: cmaes_per_profile_rtp
      scenario: officelearn-2021-rtp
      blackbox: {real_days: 1000, context: observation, eval_days: 20}
grid:
  seed: [0, 1, 2]              # 5 on a bigger node: --set grid.seed=[0,1,2,3,4]
paper: harder_offices          # the paper reports no figure on three of these offices
max_concurrent_trials: 2      # one trial per core on this machine; 16 on a 16-core node
resources_per_trial: {cpu: 1}
