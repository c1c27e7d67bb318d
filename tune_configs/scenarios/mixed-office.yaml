# A mixed office (docs/simulator.md, "Harder offices"): 500 distinct workers drawn once from
# people_seed, four response types, a multiplier per worker, heterogeneous baselines. Magnitudes
# matter here: the oracle is a continuous search (CMA-ES with restarts).
# Every parameter is explicit; `gymnasium.make(..., scenario="mixed-office", FIELD=VALUE)` overrides any.
name: mixed-office
source: extension
description: >-
  500 distinct workers on the officelearn-2021 tariff: 40% curtail_shift_2021, 20% each
  linear_2021, sinusoidal_2021 and threshold_exp_2021, each worker's multiplier uniform in
  [5, 15], baselines scaled by a lognormal of sd 0.1 per worker.
people: 500                 # simulated workers, all distinct
billed_people: 500          # the office the bill represents: cost = billed_people * mean_i(d_i . g) / 1000
heterogeneity_sd: 0.1       # sd of each worker's lognormal baseline scale (0: identical workers)
people_seed: 0              # seed of the workers' draw: baselines, then multipliers
baseline_wh: [15.09, 35.6, 123.5, 148.7, 158.49, 149.13, 159.32, 157.62, 158.8, 156.49]
floor_fraction: 0.05        # d_min = min(b) + floor_fraction * (max(b) - min(b))
ceiling_fraction: 0.95      # d_max = min(b) + ceiling_fraction * (max(b) - min(b))
tariff_usd_per_kwh: [0.103, 0.103, 0.103, 0.103, 0.103, 0.4, 0.4, 0.4, 0.103, 0.103]
points_max: 10.0            # points p = points_max / 2 * (a + 1)
response: mixed             # the workers follow `mix`
responses:                  # parameters of every response model (mixed: curtail_shift_2021's come from here)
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
mix:                        # response type -> share of the workers (largest remainder: 200, 100, 100, 100)
  shares: {curtail_shift_2021: 0.4, linear_2021: 0.2, sinusoidal_2021: 0.2, threshold_exp_2021: 0.2}
  multiplier_low: 5.0       # each worker's multiplier uniform in [low, high]
  multiplier_high: 15.0
tariffs: null               # the fixed tariff above (see officelearn-2021-rtp)
