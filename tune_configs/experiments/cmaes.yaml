# CMA-ES (the `cmaes` package through Optuna's CmaEsSampler) as the office's controller.
extends: blackbox_protocol.yaml
name: cmaes
kind: cmaes
description: CMA-ES from TOU's points, one candidate per real day, told each day's bill.
cmaes:
  sigma0: 0.3333                # the sampler's default: the box's width [-1, 1] / 6
  popsize: null                 # CMA-ES's default 4 + floor(3 ln 10) = 10 candidates per generation
