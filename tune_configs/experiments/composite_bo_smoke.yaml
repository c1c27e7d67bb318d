# A seconds-long composite_bo run: the same controller, fewer days, a smaller acquisition search.
extends: composite_bo.yaml
name: composite_bo_smoke
composite_bo:
  real_days: 30
  days_per_iteration: 5
  eval_every_days: 10
  checkpoint_every_iterations: 2
  mc_samples: 16
  num_restarts: 2
  raw_samples: 64
  maxiter: 5
  members: 16
