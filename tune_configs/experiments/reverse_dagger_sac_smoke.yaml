# A minute-long Reverse DAgger SAC run: fits every 20 days, a low ratio, fewer days.
extends: reverse_dagger_sac.yaml
name: reverse_dagger_sac_smoke
ensemble:
  members: 3
  first_fit_days: 20
  refit_every_days: 20
  max_ratio: 2
  error_high_usd: 60.0          # wide enough that the smoke's few fits already earn planning days
online:
  real_days: 200
  learning_starts_days: 50
  eval_every_days: 50
  checkpoint_every_iterations: 5
