# officelearn-2021 under real-time prices (docs/simulator.md, "Harder offices"): each day's tariff is
# one of a catalogue of 20 price profiles drawn once (catalogue_seed), chosen uniformly each day
# by the env's seeded generator and shown in the observation: a contextual problem.
# Every parameter is explicit; `gymnasium.make(..., scenario="officelearn-2021-rtp", FIELD=VALUE)` overrides any.
name: officelearn-2021-rtp
source: extension
description: >-
  The officelearn-2021 office whose tariff changes day to day: one of 20 profiles (a 3-hour
  peak starting at hour 3, 4, 5 or 6; off-peak uniform in [0.08, 0.13], peak in [0.30, 0.50]
  $/kWh), drawn uniformly each day and observed by the controller.
people: 10                  # simulated workers
billed_people: 500          # the office the bill represents: cost = billed_people * mean_i(d_i . g) / 1000
heterogeneity_sd: 0.0       # sd of each worker's lognormal baseline scale (0: identical workers)
people_seed: 0              # seed of the workers' draw when heterogeneity_sd > 0
baseline_wh: [15.09, 35.6, 123.5, 148.7, 158.49, 149.13, 159.32, 157.62, 158.8, 156.49]
floor_fraction: 0.05        # d_min = min(b) + floor_fraction * (max(b) - min(b))
ceiling_fraction: 0.95      # d_max = min(b) + ceiling_fraction * (max(b) - min(b))
tariff_usd_per_kwh: null    # no fixed tariff: each day's comes from `tariffs`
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
noise: null                 # deterministic workers (see officelearn-2021-noisy)
mix: null                   # identical workers (see mixed-office)
tariffs:                    # the catalogue of day tariffs, drawn once; each day one profile uniformly
  profiles: 20              # K
  catalogue_seed: 0
  peak_hours: 3             # the peak's length
  peak_starts: [3, 4, 5, 6] # its first hour, uniform among these
  offpeak_usd_per_kwh: [0.08, 0.13]   # uniform in [low, high], per profile
  peak_usd_per_kwh: [0.30, 0.50]      # uniform in [low, high], per profile
