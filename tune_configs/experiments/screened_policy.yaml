# A trained SAC policy deployed day by day through the model screen (rllib_office/rl/screened_policy.py):
# each day its deterministic action for the day's observation, if the online ensemble's pessimistic
# bound says it saves against TOU's points of the day, else TOU's points. It trains nothing: only
# the screen's ensemble learns, from the days deployed. docs/deploy.md advises a building with it.
name: screened_policy
kind: screened_policy
description: >-
  The shipped pretraining's deterministic policy (pretrain_sac), screened: an online ensemble of 5
  planning models fit on the run's own days (from day 10, refit every 20); the policy's action is
  deployed if the members' mean saving against TOU's points of the day, less kappa sd, is at least
  zero, else TOU's points; before the first fit the policy's action, unscreened.
scenario: officelearn-2021      # the target ("real") office
scenario_overrides: {}
seed: 0
num_env_runners: 0              # the controller bills its days itself (no env runners)
init_from: pretrain_sac         # the policy: a shipped pretraining's name, a SAC-kind run folder or checkpoint, or a bundle
screened_policy:
  real_days: 1000
  days_per_iteration: 10        # days per Tune iteration: one result, one progress step
  eval_every_days: 50           # the day's choice on a private copy of the office (never data)
  eval_days: 1                  # the office is deterministic: one day tells its cost
  checkpoint_every_iterations: 10
  model: ensemble_member        # tune_configs/planning/ensemble_member.yaml (fit on this experiment's office and seed)
  model_overrides: {}
  members: 5                    # K bootstrapped members
  first_fit_days: 10            # real days before the first fit (the policy's action and TOU's on alternate days until then)
  refit_every_days: 20          # refit on all real days so far every 20 more; the newest 20 are scored first
  warm_start: true              # a refit continues from each member's last weights
  kappa: 1.0                    # screen: deploy if mean + kappa sd over members of (policy's bill - TOU's) <= 0
score:
  window_days: 100              # trailing window of the data cost and of the final cost (as SAC's)
