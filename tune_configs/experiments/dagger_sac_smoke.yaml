# A minute-long DAgger SAC run: a small planning model, a fast-decaying ratio, fewer days.
extends: dagger_sac.yaml
name: dagger_sac_smoke
planning:
  model: planning_model_smoke   # 100 data days, 300 epochs at most
  initial_ratio: 3
  decay: 0.9                    # floor(M_i): 3, 2, 2, 2, 2, 1, ... (the floor matters within the run)
online:
  real_days: 200
  learning_starts_days: 50
  eval_every_days: 50
  checkpoint_every_iterations: 5
