# A contextual black-box controller for the real-time-price office: CMA-ES with one search per
# observed price profile (blackbox.context: observation; 20 profiles, each search started from TOU
# of its own tariff and told only its own days' bills), exploring every day or committing to the
# profile's incumbent on 3 days of 4; 5 seeds, 10,000 real days. The one-vector CMA-ES on this
# office: harder_offices_online (4,000 days) and practitioner_harder_offices; SAC: harder_offices.
# The per-profile oracle is the target; the best single vector cannot reach it.
#   rllib-office sweep rtp_contextual --out results/sweeps/rtp_contextual
#   rllib-office report results/sweeps/rtp_contextual
name: rtp_contextual
description: CMA-ES with one search per price profile (exploring every day, or every 4th) on officelearn-2021-rtp, 5 seeds, 10,000 real days.
experiments:
  - config: cmaes
    label: CMA-ES per price profile
    overrides: {name: cmaes_per_profile, blackbox: {context: observation}}
  - config: cmaes                 # each profile's incumbent on 3 of its 4 days: cheaper days, slower search
    label: CMA-ES per price profile, committing
    overrides: {name: cmaes_per_profile_commit, blackbox: {context: observation, explore_every_days: 4}}
overrides:
  scenario: officelearn-2021-rtp
  blackbox:
    real_days: 10000
    eval_days: 20             # 20 price profiles: one day no longer tells a policy's cost
grid:
  seed: [0, 1, 2, 3, 4]
paper: harder_offices          # the paper reports no figure on this office
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
