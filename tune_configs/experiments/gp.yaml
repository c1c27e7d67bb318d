# Optuna's GP sampler (Bayesian optimization) as the office's controller.
extends: blackbox_protocol.yaml
name: gp
kind: gp
description: GP-based Bayesian optimization, TOU's points first, told each day's bill.
gp:
  n_startup_trials: 10          # Optuna's default
  deterministic_objective: true # officelearn-2021 bills the same points the same (false on a noisy office)
blackbox:
  explore_every_days: 10        # commit: GP's fit grows as candidates^3 (60 candidates took 131 s on a busy
                                # 2-core machine), so a candidate every 10th day, the incumbent otherwise
