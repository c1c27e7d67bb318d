# Model-predictive control with a prior (issue 25): the shipped pretrained SAC's action of the day's
# tariff is the first day's plan; the next days until the first fit explore around the least-billed
# day so far (the anchor); then each day's plan (CMA-ES on the members' mean bill) starts from the
# anchor and stays within trust_radius of it, and a day whose plan fails the screen deploys the
# anchor if the screen says it beats TOU's points (else TOU's).
extends: model_predictive.yaml
name: model_predictive_prior
description: >-
  model_predictive.yaml's controller with the shipped pretrained SAC as its prior: the first day deploys
  its action of the day's tariff, the next 29 explore around the least-billed deployed day (the anchor), each
  plan (CMA-ES on the members' mean bill) starts from the anchor within a trust region, and a screened-out
  day deploys the anchor if the members say it beats TOU's points, else TOU's.
model_predictive:
  prior: pretrain_sac           # rllib_office/pretrained/pretrain_sac: its deterministic action per tariff
  first_fit_days: 30            # day 1 the prior's action, then 29 days around the anchor before the first fit
  refit_every_days: 10          # refit on all real days so far every 10 more
  first_days_sigma: 0.3         # before the first fit: the anchor + N(0, 0.3^2) per hour (seeded), clipped
  exploration: mean             # the members' mean bill (the first days are the exploration)
  plan_from: best_billed        # CMA-ES's mean: the least-billed deployed day of the tariff (the prior's action first)
  trust_radius: 0.3             # a plan moves at most 0.3 (action units) from the anchor in each hour
  trust_growth: 1.0             # a fixed radius (growing it cost more on seed 1: docs/method.md)
  trust_patience_days: 20
  screen_anchor: false          # true: a plan must also pass the screen against the anchor's points
