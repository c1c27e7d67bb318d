# What a practitioner would pick on the harder offices: the black-box optimizers of the
# practitioner sweep (CMA-ES, TPE, GP, random search; one points vector per real day) on the
# noisy, mixed and real-time-price offices, 5 seeds, 2,000 real days (the practitioner sweep's
# horizon), policies evaluated on 20 days as in harder_offices. SAC on these offices:
# harder_offices (Online and Offline-Online, 4,000 days). GP is told its objective is noisy on all
# three (gp.deterministic_objective: false): the noisy office's bills and the rtp office's prices
# change from day to day; the mixed office would allow true, one setting keeps one GP.
#   rllib-office sweep practitioner_harder_offices --out results/sweeps/practitioner_harder_offices
#   rllib-office report results/sweeps/practitioner_harder_offices
name: practitioner_harder_offices
description: CMA-ES, TPE, GP and random search on the noisy, mixed and real-time-price offices, 5 seeds, 2,000 real days.
experiments:
  - {config: cmaes, label: CMA-ES}
  - {config: tpe, label: TPE}
  - {config: gp, label: GP (a candidate every 10th day), overrides: {gp: {deterministic_objective: false}}}
  - {config: random_search, label: random search}
overrides:
  blackbox:
    real_days: 2000
    eval_days: 20             # noisy days and 20 price profiles: one day no longer tells a point's cost
grid:
  scenario: [officelearn-2021-noisy, mixed-office, officelearn-2021-rtp]
  seed: [0, 1, 2, 3, 4]
paper: harder_offices          # the paper reports no figure on these offices
max_concurrent_trials: 2      # one trial per core on this machine; raise it on a cluster
resources_per_trial: {cpu: 1}
