# The paper's future work beside what it tried: Reverse DAgger SAC (screened by the online planning
# ensemble, rllib_office.planning.ensemble) and Offline-Reverse-DAgger SAC with and without the
# screen (with it: offline_reverse_dagger_sac_screened.yaml) and with the disagreement filter, against Online, Offline-Online and
# DAgger SAC and the best black-box controller (CMA-ES), officelearn-2021, 5 seeds, 2,000 real
# days. The Offline-* arms start from pretrain.run (a finished pretrain_sac run; trained first into
# OUT/pretrain when it is missing).
#   rllib-office sweep future_work --out results/sweeps/future_work
#   rllib-office report results/sweeps/future_work
name: future_work
description: Reverse DAgger SAC with and without pretraining and the model screen beside Online, Offline-Online, DAgger SAC and CMA-ES, 5 seeds.
experiments:
  - {config: online_sac, label: Online SAC, overrides: {online: {real_days: 2000}}}
  - {config: offline_online_sac, label: Offline-Online SAC, overrides: {online: {real_days: 2000}}}
  - {config: dagger_sac, label: DAgger SAC, overrides: {online: {real_days: 2000}}}
  - config: reverse_dagger_sac
    label: Reverse DAgger SAC screened
    overrides: {name: reverse_dagger_sac_screened, online: {real_days: 2000}, ensemble: {screen_candidates: 8}}
  - {config: offline_reverse_dagger_sac, label: Offline-Reverse-DAgger SAC, overrides: {online: {real_days: 2000}}}
  - {config: offline_reverse_dagger_sac_screened, label: Offline-Reverse-DAgger SAC screened}
  - config: offline_reverse_dagger_sac   # the disagreement filter (off by default; docs/results.md)
    label: Offline-Reverse-DAgger SAC filtered
    overrides: {name: offline_reverse_dagger_sac_filtered, online: {real_days: 2000}, ensemble: {max_disagreement_usd: 5.0}}
  - {config: cmaes, label: CMA-ES, overrides: {blackbox: {real_days: 2000}}}
grid:
  seed: [0, 1, 2, 3, 4]
pretrain:
  experiment: pretrain_sac
  run: results/pretrain_sac
max_concurrent_trials: 2      # one trial per core on this machine; raise it on a cluster
resources_per_trial: {cpu: 1}
