# A seconds-long random_search run: the same protocol, fewer days.
extends: random_search.yaml
name: random_search_smoke
blackbox:
  real_days: 100
  checkpoint_every_iterations: 5
