# Model-predictive control (issue 25): each real day, the points that minimize the online
# ensemble's predicted bill under that day's tariff (cmaes.CMA against the members), screened
# against TOU's points of the day (planning/screen.py). Learns from its own days only.
name: model_predictive
kind: model_predictive
description: >-
  Online ensemble of 5 planning models fit on the run's own days (from day 10, refit every 20); each day
  CMA-ES (20 generations x 12) minimizes one Thompson-drawn member's bill of the day's tariff; the plan is
  deployed if the members' mean saving against TOU's points of the day, less kappa sd, is positive, else
  the members' mean plan if it passes, else TOU's points.
scenario: officelearn-2021      # the target ("real") office
scenario_overrides: {}
seed: 0
num_env_runners: 0              # the controller bills its days itself (no env runners)
model_predictive:
  real_days: 1000
  days_per_iteration: 10        # days per Tune iteration: one result, one progress step
  eval_every_days: 50           # the mean plan, screened, on a private copy of the office (never data)
  eval_days: 1                  # the office is deterministic: one day tells its cost
  checkpoint_every_iterations: 10
  model: ensemble_member        # tune_configs/planning/ensemble_member.yaml (fit on this experiment's office and seed)
  model_overrides: {}
  members: 5                    # K bootstrapped members
  first_fit_days: 10            # real days before the first fit
  refit_every_days: 20          # refit on all real days so far every 20 more; the newest 20 are scored first
  warm_start: true              # a refit continues from each member's last weights
  first_days_sigma: 0.15        # before the first fit: TOU's action of the day + N(0, 0.15^2) per hour (seeded), clipped
  exploration: thompson         # thompson (one member a day) | optimism (mean - beta sd) | mean (greedy)
  optimism_beta: 1.0            # optimism only: the members' sd of the bill subtracted from their mean
  kappa: 0.0                    # screen: deploy if mean + kappa sd over members of (plan's bill - TOU's) <= 0
  cma_generations: 20           # CMA-ES's fixed budget per plan: generations x popsize candidates
  cma_popsize: 12
  cma_sigma0: 0.3               # CMA-ES's initial step (action units; the box is [-1, 1])
  plan_from: yesterday          # CMA-ES's mean: the last deployed plan for the same tariff (else TOU's action)
  trust_radius: 0.2             # a plan moves at most 0.2 (action units) from that mean in each hour; null: the whole box
  trust_growth: 1.0             # the radius times this per trust_patience_days days without a cheaper bill (1: fixed)
  trust_patience_days: 20
  prior: null                   # a pretrained SAC bundle whose action per tariff is the prior (null: TOU's action)
  screen_anchor: false          # true: a plan must also pass the screen against the least-billed day's points
  probe: null                   # conservative probes beyond the trust radius (model_predictive_prior_probe.yaml); null: none
score:
  window_days: 100              # trailing window of the data cost and of the final cost (as SAC's)
