# A seconds-long gp run: the same protocol, fewer days.
extends: gp.yaml
name: gp_smoke
blackbox:
  real_days: 100
  checkpoint_every_iterations: 5
