# The paper's SAC protocol (docs/method.md), shared by every experiment through `extends:`.
# Not runnable alone: an experiment adds its `name`, `kind` and schedule.
scenario: officelearn-2021      # the target ("real") office: curtail_shift_2021 workers
scenario_overrides: {}
seed: 0
num_env_runners: 0              # the driver's own env runner: on 2 cores more runners only cost
sac:
  hidden: [256, 256]            # actor and critics: two hidden layers of 256 units
  activation: tanh
  actor_lr: 3.0e-4              # Adam lr 3e-4, betas (0.9, 0.999)
  critic_lr: 3.0e-4
  alpha_lr: 3.0e-4
  adam_betas: [0.9, 0.999]
  gamma: 0.99                   # RLlib's default (one-day episodes: no bootstrapping happens)
  tau: 0.005                    # RLlib's default
  initial_alpha: 1.0            # RLlib's default
  twin_q: true
  batch_size: 256               # RLlib's default train batch
  target_entropy: auto          # RLlib's default -|A| = -10; lower (e.g. -20): a less random deployed action
score:
  window_days: 100              # trailing window of the data cost and of the final cost
  dip_days: 500                 # a fine-tuning's dip: its worst trailing window above its first evaluation, in these days
