# A seconds-long model_predictive_prior run: the same controller, fewer days, a smaller planner.
extends: model_predictive_prior.yaml
name: model_predictive_prior_smoke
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
