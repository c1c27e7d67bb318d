# The black-box controllers' protocol (rllib_office.blackbox), shared through `extends:`.
# Not runnable alone: an experiment adds its `name`, `kind` and the sampler's options.
# Each real day deploys one points vector on the target office and tells the optimizer its bill.
scenario: officelearn-2021      # the target ("real") office, as in the SAC experiments
scenario_overrides: {}
seed: 0
num_env_runners: 0              # the controller bills its days itself (no env runners)
blackbox:
  real_days: 2000
  days_per_iteration: 10        # days per Tune iteration: one result, one progress step
  eval_every_days: 50           # the incumbent, on a private copy of the office (never data)
  eval_days: 1                  # the office is deterministic: one day tells its cost
  checkpoint_every_iterations: 20
  start_from: tou               # TOU's points are the first candidate (and CMA-ES's mean)
  explore_every_days: 1         # 1: a new candidate every day; k > 1: the incumbent on all days but every k-th
  incumbent_min_days: 1         # days billed before a point may be the incumbent (raise on a noisy office)
  context: none                 # observation: one search per distinct observation (officelearn-2021-rtp's
                                # 20 price profiles), each started from TOU of its own tariff
score:
  window_days: 100              # trailing window of the data cost and of the final cost (as SAC's)
