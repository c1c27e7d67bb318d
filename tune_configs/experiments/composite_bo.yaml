# Composite Bayesian optimization (issue 25): a GP on each hour's demand (BoTorch SingleTaskGP,
# 10 outputs), each day qUCB of the day's bill of that demand (Office.outcome's, under the day's
# tariff) maximized by optimize_acqf, screened against TOU's points of the day
# (planning/screen.py) over joint posterior draws. Learns from its own days only.
name: composite_bo
kind: composite_bo
description: >-
  A 10-output GP on the hourly demand of the run's own days (hyperparameters refit each time the days grow
  by half); each day optimize_acqf maximizes qUCB of minus the day's bill under the day's tariff within 0.25
  (action units) of the best day seen; the plan is deployed if 32 joint posterior draws give a saving
  against TOU's points of the day, less kappa sd, that is positive, else the posterior-mean plan if it
  passes, else TOU's points.
scenario: officelearn-2021      # the target ("real") office
scenario_overrides: {}
seed: 0
num_env_runners: 0              # the controller bills its days itself (no env runners)
composite_bo:
  real_days: 1000
  days_per_iteration: 10        # days per Tune iteration: one result, one progress step
  eval_every_days: 50           # the posterior-mean plan, screened, on a private copy of the office (never data)
  eval_days: 1                  # the office is deterministic: one day tells its cost
  checkpoint_every_iterations: 10
  first_fit_days: 3             # real days before the first GP: TOU's action + N(0, sigma^2) per hour
  first_days_sigma: 0.05
  refit_growth: 1.5             # refit the GP's hyperparameters when the days have grown by half
  max_train_days: 150           # the GP conditions on the newest 150 days
  acquisition: qucb             # qucb | qlognei | qsimple_regret
  ucb_beta: 1.0                 # qucb: the posterior sd's weight (BoTorch's beta)
  mc_samples: 32                # SobolQMCNormalSampler samples of the acquisition
  num_restarts: 2               # optimize_acqf: L-BFGS-B restarts
  raw_samples: 128              # optimize_acqf: raw samples the restarts are chosen from
  maxiter: 10                   # optimize_acqf: L-BFGS-B iterations per restart
  trust_radius: 0.25            # a plan moves at most 0.25 (action units) per hour from the best day seen
  members: 32                   # the screen: joint posterior draws of the plan's and TOU's bills
  kappa: 2.0                    # screen: deploy if mean + kappa sd over draws of (plan's bill - TOU's) <= 0
  torch_threads: 1              # one core per trial
score:
  window_days: 100              # trailing window of the data cost and of the final cost (as SAC's)
