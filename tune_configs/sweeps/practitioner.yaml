# What a practitioner would pick instead of SAC: black-box optimizers deploying one points vector
# per real day (CMA-ES, TPE, GP, random search; rllib_office.blackbox) beside Online and
# Offline-Online SAC, on officelearn-2021, 5 seeds, 2,000 real days. Offline-Online SAC
# fine-tunes pretrain_sac's final checkpoint: results/pretrain_sac when finished, else trained there.
#   rllib-office sweep practitioner --out results/sweeps/practitioner
#   rllib-office report results/sweeps/practitioner
name: practitioner
description: Black-box optimizers as controllers beside Online and Offline-Online SAC, 5 seeds, 2,000 real days.
experiments:
  - {config: online_sac, label: Online SAC, overrides: {online: {real_days: 2000}}}
  - {config: offline_online_sac, label: Offline-Online SAC, overrides: {online: {real_days: 2000}}}
  - {config: cmaes, label: CMA-ES, overrides: {blackbox: {real_days: 2000}}}
  - {config: tpe, label: TPE, overrides: {blackbox: {real_days: 2000}}}
  - {config: gp, label: GP (a candidate every 10th day), overrides: {blackbox: {real_days: 2000}}}
  - {config: random_search, label: random search, overrides: {blackbox: {real_days: 2000}}}
grid:
  seed: [0, 1, 2, 3, 4]
pretrain:
  experiment: pretrain_sac
  run: results/pretrain_sac
max_concurrent_trials: 2      # one trial per core on this machine; raise it on a cluster
resources_per_trial: {cpu: 1}
