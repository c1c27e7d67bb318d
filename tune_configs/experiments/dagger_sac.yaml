# DAgger SAC (Alg. 1): SAC on real days mixed with planning-model days at a decaying ratio.
extends: online_sac.yaml
name: dagger_sac
kind: dagger_sac
description: >-
  The planning model is fit on 1000 random days of the office first (real days: they count toward
  data cost, billed as TOU); then each iteration deploys 10 real days and adds floor(M_i) x 10 planning
  days to the same replay buffer, M_1 = 10, M_{i+1} = 0.99 M_i.
planning:
  model: planning_model         # tune_configs/planning/planning_model.yaml (fit on this experiment's office and seed)
  model_overrides: {}
  initial_ratio: 10             # M_1: planning days per real day in the first blending iteration
  decay: 0.99                   # beta: M_{i+1} = beta M_i
online:
  real_days: 2000               # all real days, the planning model's 1000 included
