# A seconds-long model_predictive_prior_probe run: the same controller, fewer days, a smaller planner
# (model_predictive_prior_smoke.yaml's sizes), probes every 3 days.
extends: model_predictive_prior_probe.yaml
name: model_predictive_prior_probe_smoke
model_predictive:
  real_days: 40
  days_per_iteration: 5
  eval_every_days: 10
  checkpoint_every_iterations: 2
  members: 3
  first_fit_days: 10
  refit_every_days: 10
  cma_generations: 8
  cma_popsize: 8
  model_overrides: {max_epochs: 40, patience_epochs: 10}
  probe:
    every_days: 3
