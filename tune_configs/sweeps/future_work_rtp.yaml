# The future-work controllers on the real-time-price office: Reverse DAgger SAC with the model
# screen (its ensemble bills each day at the day's drawn tariff), without pretraining and
# fine-tuning pretrain_sac_rtp (offline_reverse_dagger_sac_screened.yaml; and unscreened), beside Online SAC,
# CMA-ES with one points vector and CMA-ES with one search per price profile;
# officelearn-2021-rtp, 5 seeds, 2,000 real days, policies evaluated on 20 days (20 profiles).
# The pretrained arms need results/pretrain_sac_rtp (trained first when missing, from
# offline_data/rtp).
#   rllib-office dataset generate rtp --out offline_data/rtp
#   rllib-office sweep future_work_rtp --out results/sweeps/future_work_rtp
#   rllib-office report results/sweeps/future_work_rtp
name: future_work_rtp
description: Screened (Offline-)Reverse DAgger SAC beside Online SAC and CMA-ES (one vector, per profile) on officelearn-2021-rtp, 5 seeds, 2,000 real days.
experiments:
  - {config: online_sac, label: Online SAC, overrides: {online: {real_days: 2000, eval_days: 20}}}
  - config: reverse_dagger_sac
    label: Reverse DAgger SAC screened
    overrides:
      name: reverse_dagger_sac_screened
      online: {real_days: 2000, eval_days: 20}
      ensemble: {screen_candidates: 8}
  - config: offline_reverse_dagger_sac_screened
    label: Offline-Reverse-DAgger SAC screened
    overrides: {online: {eval_days: 20}}
  - config: offline_reverse_dagger_sac   # unscreened: what the screen does here (docs/offices.md)
    label: Offline-Reverse-DAgger SAC
    overrides: {online: {real_days: 2000, eval_days: 20}}
  - {config: cmaes, label: CMA-ES, overrides: {blackbox: {real_days: 2000, eval_days: 20}}}
  - config: cmaes
    label: CMA-ES per price profile
    overrides: {name: cmaes_per_profile, blackbox: {real_days: 2000, context: observation, eval_days: 20}}
overrides:
  scenario: officelearn-2021-rtp
grid:
  seed: [0, 1, 2, 3, 4]
pretrain:
  experiment: pretrain_sac_rtp
  run: results/pretrain_sac_rtp
paper: harder_offices          # the paper reports no figure on this office
max_concurrent_trials: 2
resources_per_trial: {cpu: 1}
