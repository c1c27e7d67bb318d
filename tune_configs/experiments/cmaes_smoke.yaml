# A seconds-long cmaes run: the same protocol, fewer days.
extends: cmaes.yaml
name: cmaes_smoke
blackbox:
  real_days: 100
  checkpoint_every_iterations: 5
