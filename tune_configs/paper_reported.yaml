# What the paper reported (experiments.md, "What the paper reported"), set beside our figures in
# `rllib-office report`. A sweep names its section (`paper: main`); figures are by experiment kind.
# Numbers the paper gives only roughly ("about") are written as given; `note` is its words.
source: >-
  Jang, Spangher, Khattar, Agwan, Nadarajah, Spanos: Offline-Online Reinforcement Learning for
  Energy Pricing in Office Demand Response (figures read off its text)
sections:
  main:
    online_sac:
      data_cost_days: 8000
      note: does not beat TOU in its first 4000 days
    offline_online_sac:
      data_cost_days: 0
      converged_usd_per_year: 20500
      note: beats TOU from day 0, converges within about 1000 days; saves about $78/day against $45/day for TOU
    dagger_sac:
      data_cost_days: 4000
      note: halves Online SAC's data cost
    offline_dagger_sac:
      note: stays near TOU for 4000 days
    two_stage_dagger_sac:
      note: unstable after the switch to DAgger mixing
  pretrain_ablation:
    offline_online_sac:
      converged_usd_per_year: 20900
      note: pretraining checkpoints 50 to 600 all converge near $20,900/yr within about 1400 days
