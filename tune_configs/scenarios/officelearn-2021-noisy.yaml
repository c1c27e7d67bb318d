# officelearn-2021 with day-to-day noise (docs/simulator.md, "Harder offices"): its workers, tariff
# and billing, but each day each worker ignores the points with probability 0.1, and every hour
# of every worker is scaled by a mean-1 lognormal. Drawn from the env's seeded generator.
# Every parameter is explicit; `gymnasium.make(..., scenario="officelearn-2021-noisy", FIELD=VALUE)` overrides any.
name: officelearn-2021-noisy
source: extension
description: >-
  The officelearn-2021 office with noisy workers: each day each of the 10 workers ignores the
  points with probability 0.1 (its demand is its baseline), and every hour of every worker is
  multiplied by exp(0.15 z - 0.15^2 / 2), z ~ N(0, 1). The oracle minimizes the expected cost.
people: 10                  # simulated workers
billed_people: 500          # the office the bill represents: cost = billed_people * mean_i(d_i . g) / 1000
heterogeneity_sd: 0.0       # sd of each worker's lognormal baseline scale (0: identical workers)
people_seed: 0              # seed of the workers' draw when heterogeneity_sd > 0
baseline_wh: [15.09, 35.6, 123.5, 148.7, 158.49, 149.13, 159.32, 157.62, 158.8, 156.49]
floor_fraction: 0.05        # d_min = min(b) + floor_fraction * (max(b) - min(b))
ceiling_fraction: 0.95      # d_max = min(b) + ceiling_fraction * (max(b) - min(b))
tariff_usd_per_kwh: [0.103, 0.103, 0.103, 0.103, 0.103, 0.4, 0.4, 0.4, 0.103, 0.103]
points_max: 10.0            # points p = points_max / 2 * (a + 1)
response: curtail_shift_2021   # which entry of `responses` the workers follow
responses:                  # parameters of every response model
  linear: {multiplier: 10.0}
  sinusoidal: {multiplier: 10.0}
  threshold_exp: {}
  curtail_shift: {fixed: 0.4, curtail: 0.3, shift: 0.3, curtail_hours: 3, shift_window: 3}
  linear_2021: {multiplier: 10.0}
  sinusoidal_2021: {multiplier: 10.0}
  threshold_exp_2021: {multiplier: 10.0}
  curtail_shift_2021: {fixed: -0.1, curtail: 0.4, shift: 0.7, curtail_hours: 5, shift_window: 3}
reward: log_cost_regularized   # log_cost_regularized | log_cost | neg_cost
penalty_lambda: 10.0
d_hat_wh: 796.6             # 0.5 * 10 * 159.32: minimal Wh per person per day the grid must sell
business_days_per_year: 250
social_game_usd_per_year: 10000.0
carbon_lb_per_kwh: 0.52     # PG&E
observation: [price]        # any of: price, prev_demand, round_day
episode_days: 1             # one day per episode, as in the paper
noise:                      # each day: who ignores the points, then a mean-1 lognormal per worker and hour
  ignore_probability: 0.1   # q: the worker's demand that day is its baseline
  sigma: 0.15               # every hour times exp(sigma z - sigma^2 / 2), z ~ N(0, 1)
mix: null                   # identical workers (see mixed-office)
tariffs: null               # the fixed tariff above (see officelearn-2021-rtp)
