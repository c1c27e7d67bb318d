# model_predictive in minutes: the smoke experiments, one seed.
#   rllib-office sweep model_predictive_smoke --out results/sweeps/model_predictive_smoke
#   rllib-office report results/sweeps/model_predictive_smoke
name: model_predictive_smoke
description: model_predictive beside GP on smoke budgets, one seed.
experiments:
  - {config: model_predictive_smoke, label: model-predictive}
  - {config: model_predictive_prior_smoke, label: model-predictive (pretrained prior)}
  - {config: gp_smoke, label: GP}
grid:
  seed: [0]
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
