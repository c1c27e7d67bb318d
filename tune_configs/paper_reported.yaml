# What the paper reported, set beside our figures in `rllib-office report`: only what its text
# says, quoted (`quote`), with where in the paper it is said (`where`). A figure read off a plot
# would be marked "(read off Fig. N)"; none is used here. Numbers the text gives only roughly
# ("about") are written as given. A sweep names its section (`paper: main`); figures are by
# experiment kind. Savings are against Flat (no Social Game), as the paper states them.
source: >-
  Jang, Spangher, Khattar, Agwan, Nadarajah, Spanos: Offline-Online Reinforcement Learning for
  Energy Pricing in Office Demand Response: Lowering Energy and Data Costs
baselines:
  tou:
    savings_usd_per_day: 45
    quote: TOU provides "$45 in savings a day"
    where: results, Offline-Online SAC against the baselines
sections:
  main:
    online_sac:
      data_cost_days: 8000
      quote: >-
        "fails to beat the TOU and Flat Pricing baselines" for the first 4000 steps; "Online SAC
        has a data cost of 8000 days (32 years)"
      where: results, Online SAC
    offline_online_sac:
      data_cost_days: 0
      savings_usd_per_day: 78
      quote: >-
        "an effective data cost of 0 sampled steps"; "converges to a price controller that appears
        to provide over 7000$ in energy savings per year, with just 1000 days worth of simulated
        training data"; "converged at $78 in savings a day"
      where: results, Offline-Online SAC
    dagger_sac:
      data_cost_days: 3750
      quote: >-
        "reducing the data cost by a factor of 2 compared to the Online controller"; "only require
        15 years to converge to TOU" (15 years = 3,750 business days)
      where: results, DAgger SAC
    offline_dagger_sac:
      quote: '"performing only marginally better than TOU for the first 4000 days"'
      where: results, Offline-DAgger SAC
    two_stage_dagger_sac:
      quote: >-
        "does converge to a cost similar to TOU faster than Online SAC", but "energy costs began
        to spike instead of decrease, at around 7000 steps"
      where: supplementary material, 2-Stage DAgger SAC
  two_stage:
    online_sac:
      data_cost_days: 8000
      quote: '"Online SAC has a data cost of 8000 days (32 years)"'
      where: results, Online SAC
    two_stage_dagger_sac:
      quote: >-
        "does converge to a cost similar to TOU faster than Online SAC", but "energy costs began
        to spike instead of decrease, at around 7000 steps"
      where: supplementary material, 2-Stage DAgger SAC
  pretrain_ablation:
    offline_online_sac:
      converged_usd_per_year: 20500
      quote: >-
        "even a small amount of pretraining results in a model that converges to around $20500 in
        annual energy costs far quicker than Online SAC"; "an almost two-fold increase in required
        training data for full convergence in the worst case (comparing checkpoint 200 with
        checkpoint 400)". No other figure of the ablation is in the text.
      where: results, pretraining ablation
