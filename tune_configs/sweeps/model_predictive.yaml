# Model-predictive control (issue 25) beside the black-box GP it should beat, on officelearn-2021,
# 3 seeds, 1,000 real days.
#   rllib-office sweep model_predictive --out results/sweeps/model_predictive
#   rllib-office report results/sweeps/model_predictive
name: model_predictive
description: Model-predictive control on the online ensemble (without and with the pretrained prior) beside Optuna's GP, 3 seeds, 1,000 real days.
experiments:
  - {config: model_predictive, label: model-predictive (Thompson)}
  - {config: model_predictive_prior, label: model-predictive (pretrained prior)}
  - {config: gp, label: GP (a candidate every 10th day), overrides: {blackbox: {real_days: 1000}}}
grid:
  seed: [0, 1, 2]
max_concurrent_trials: 2      # one trial per core on this machine; raise it on a cluster
resources_per_trial: {cpu: 1}
