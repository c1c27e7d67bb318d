# A seconds-long tpe run: the same protocol, fewer days.
extends: tpe.yaml
name: tpe_smoke
blackbox:
  real_days: 100
  checkpoint_every_iterations: 5
