# Offline-Online SAC from the suite's shipped pretrainings, the recipe offline_to_online's goal is
# measured against, on both offices the goal names: officelearn-2021 from pretrain_sac (15 epochs on
# the paper dataset) and officelearn-2021-rtp from pretrain_sac_rtp (5 epochs on the rtp dataset),
# 5 seeds x 2,000 real days (docs/offline_algorithms.md, "From the shipped pretrainings"). Nothing
# to train first: both bundles ship in rllib_office/pretrained/.
#   rllib-office sweep offline_to_online_shipped --out results/sweeps/offline_to_online_shipped
#   rllib-office report results/sweeps/offline_to_online_shipped
name: offline_to_online_shipped
description: >-
  Offline-Online SAC fine-tuned from the shipped pretrainings: pretrain_sac on officelearn-2021,
  pretrain_sac_rtp on officelearn-2021-rtp, 5 seeds x 2,000 real days.
expect: >-
  The goal of offline_to_online: a data cost of 0 and no trailing window above TOU in every seed,
  within 1% of the oracle by day 2,000, regret by day 1,000 below $23,614 (future_work's
  Offline-Online SAC).
experiments:
  - {config: offline_online_sac, label: Offline-Online SAC (shipped pretrain_sac), overrides: {name: offline_online_sac_shipped, init_from: pretrain_sac}}
  - {config: offline_online_sac, label: Offline-Online SAC rtp (shipped pretrain_sac_rtp), overrides: {name: offline_online_sac_rtp_shipped, init_from: pretrain_sac_rtp, scenario: officelearn-2021-rtp, online: {eval_days: 20}}}
overrides:
  online: {real_days: 2000}
grid:
  seed: [0, 1, 2, 3, 4]
paper: offline_to_online
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
