# A seconds-long gp run: the same protocol, fewer days.
extends: gp.yaml
name: gp_smoke
blackbox:
  real_days: 30
  explore_every_days: 1       # 20 GP candidates after the 10 startup ones
  checkpoint_every_iterations: 5
