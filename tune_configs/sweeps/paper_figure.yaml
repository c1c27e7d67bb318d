# The paper's main figure: Online, Offline-Online, DAgger and Offline-DAgger SAC, 5 seeds each,
# on the officelearn-2021 office (docs/method.md). Offline-Online and Offline-DAgger fine-tune
# pretrain_sac's final checkpoint: results/pretrain_sac when it is finished, else trained there
# first. DAgger's 1000 planning-model real days are drawn to the right (rllib-office report).
#   rllib-office sweep paper_figure --out results/sweeps/paper_figure
name: paper_figure
description: Cost against real days of the four SAC controllers, 5 seeds each.
experiments:
  - {config: online_sac, label: Online SAC}
  - {config: offline_online_sac, label: Offline-Online SAC}
  - {config: dagger_sac, label: DAgger SAC}
  - {config: offline_dagger_sac, label: Offline-DAgger SAC}
overrides:
  online:
    real_days: 10000          # the paper's x-axis: Online SAC's data cost is about 8000 days
grid:
  seed: [0, 1, 2, 3, 4]       # 5 trials for every curve; the report gives mean and standard error
pretrain:
  experiment: pretrain_sac
  run: results/pretrain_sac
max_concurrent_trials: 2      # one trial per core on this machine; raise it on a cluster
resources_per_trial: {cpu: 1}
