# Balanced replay (online.offline_fraction) on the full protocol: Offline-Online SAC fine-tuned
# from pretrain_sac with 0 (the paper's method) or 35% of each batch from the pretraining's
# dataset, officelearn-2021, 5 seeds, 2,000 real days (the future_work protocol).
#   rllib-office sweep balanced_replay --out results/sweeps/balanced_replay
#   rllib-office report results/sweeps/balanced_replay
name: balanced_replay
description: Offline-Online SAC with and without balanced replay (35% of each batch from the offline dataset), 5 seeds.
expect: >-
  Both below TOU from day 0 in most seeds; without balanced replay a rise above TOU after
  fine-tuning starts in some seeds (future_work: data cost 0, 569, 0 on seeds 0-2).
experiments:
  - {config: offline_online_sac, label: Offline-Online SAC, overrides: {online: {real_days: 2000}}}
grid:
  seed: [0, 1, 2, 3, 4]
  online.offline_fraction: [0.0, 0.35]
pretrain:
  experiment: pretrain_sac
  run: results/pretrain_sac
max_concurrent_trials: 2      # one trial per core on this machine; raise it on a cluster
resources_per_trial: {cpu: 1}
