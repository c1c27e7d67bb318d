# Optuna's multivariate TPE as the office's controller.
extends: blackbox_protocol.yaml
name: tpe
kind: tpe
description: Multivariate TPE, TOU's points first, one candidate per real day, told each day's bill.
tpe:
  n_startup_trials: 10          # Optuna's default: random candidates before the model is used
  n_ei_candidates: 24           # Optuna's default
  multivariate: true
