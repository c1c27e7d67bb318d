# A minute-long 2-Stage DAgger SAC run: blending from day 100 (planning_model_smoke's data_days).
extends: dagger_sac_smoke.yaml
name: two_stage_dagger_sac_smoke
kind: two_stage_dagger_sac
description: two_stage_dagger_sac with dagger_sac_smoke's model, schedule and days.
