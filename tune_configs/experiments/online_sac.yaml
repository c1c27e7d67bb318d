# Online SAC: trained only on target-environment (real) days.
extends: sac_protocol.yaml
name: online_sac
kind: online_sac
description: SAC from scratch on the officelearn-2021 office, one update per real day.
online:
  real_days: 2000
  days_per_iteration: 10        # days deployed with one policy before it learns from them
  updates_per_day: 1.0          # gradient steps per real day (RLlib SAC's native ratio)
  learning_starts_days: 256     # one batch of real days before the first update
  actor_starts_days: 0          # critic warm-up: real days before the actor's first update (0: with the critic)
  replay_capacity: 1000000
  eval_every_days: 50           # the deterministic policy, evaluated (never counted as data)
  eval_days: 1                  # the office is deterministic: one day tells its cost
  checkpoint_every_iterations: 20
  explore_every_iterations: 1   # 1: the stochastic policy every day (RLlib's SAC); k: every k-th iteration, deterministic otherwise
  checkpoints_to_keep: 2         # older ones are deleted (a 4,000-day run kept 104 MB of them)
  offline_fraction: 0.0          # share of each update's batch from the pretraining's dataset (kinds with init_from; RLPD: 0.5)
