# Model-predictive control with a prior (issue 25): the shipped pretrained SAC's action of the day's
# tariff is the first day's plan; the first days explore around the least-billed day so far (the
# anchor), every plan starts from the anchor and stays within trust_radius of it, and a day whose
# plan fails the screen deploys the anchor if the screen says it beats TOU's points (else TOU's).
extends: model_predictive.yaml
name: model_predictive_prior
description: >-
  model_predictive.yaml's controller with the shipped pretrained SAC as its prior: the first day deploys
  its action of the day's tariff, the next explore around the least-billed deployed day (the anchor), each
  plan (CMA-ES on a Thompson-drawn member) starts from the anchor within a trust region, and a screened-out
  day deploys the anchor if the members say it beats TOU's points, else TOU's.
model_predictive:
  prior: pretrain_sac           # rllib_office/pretrained/pretrain_sac: its deterministic action per tariff
  plan_from: best_billed        # CMA-ES's mean: the least-billed deployed day of the tariff (the prior's action first)
  first_days_sigma: 0.3         # before the first fit: the anchor + N(0, 0.3^2) per hour (seeded), clipped
  trust_radius: 0.3             # a plan moves at most 0.3 (action units) from the anchor in each hour
  trust_growth: 1.5             # the radius times 1.5 for every 20 days without a bill below the anchor's
  trust_patience_days: 20
  screen_anchor: false          # true: a plan must also pass the screen against the anchor's points
