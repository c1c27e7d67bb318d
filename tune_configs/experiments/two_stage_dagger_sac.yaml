# 2-Stage DAgger SAC: Online SAC from day 0; DAgger blending once the planning model exists.
extends: dagger_sac.yaml
name: two_stage_dagger_sac
kind: two_stage_dagger_sac
description: >-
  Online SAC on the office; at day 1000 (the planning model's data_days) the model is fit on the
  run's own first 1000 real days and blending starts (M_1 = 10, beta = 0.99); no extra data days.
