# Reverse DAgger SAC (the paper's future work): real days first, planning days as the model earns them.
extends: online_sac.yaml
name: reverse_dagger_sac
kind: reverse_dagger_sac
description: >-
  Online SAC whose real days also fit an online ensemble of 5 planning models (from day 50, refit on
  all real days every 50); its error on the newest 50 days, before they enter the fit, sets the planning
  days per real day: 0 at $25/day mean absolute error of the bill or worse, rising linearly to 10 at $10.
ensemble:
  model: ensemble_member        # tune_configs/planning/ensemble_member.yaml (fit on this experiment's office and seed)
  model_overrides: {}
  members: 5                    # K bootstrapped members
  first_fit_days: 50            # real days before the first fit
  refit_every_days: 50          # N: refit on all real days so far every N more; the newest N are scored first
  warm_start: true              # a refit continues from each member's last weights
  max_ratio: 10                 # planning days per real day at a tracked error of error_low_usd or less (DAgger's M_1)
  error_high_usd: 25.0          # tracked $/day MAE at or above which no planning days are added
  error_low_usd: 10.0           # tracked $/day MAE at or below which max_ratio is reached
  max_disagreement_usd: null    # drop planning days whose bill the members' sd exceeds ($); null keeps them all
  screen_candidates: null       # exploratory candidates per real day screened by the ensemble; null: deploy the exploration policy's draw
  screen_kappa: 1.0             # a candidate passes if mean + kappa sd (over members) of its bill minus TOU's is <= 0
online:
  real_days: 2000
