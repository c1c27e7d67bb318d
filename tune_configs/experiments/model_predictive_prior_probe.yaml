# Model-predictive control with a prior and conservative probes: model_predictive_prior.yaml's
# controller, plus on at most one day in `every_days` a plan over the whole box for one
# Thompson-drawn member, deployed where that member bills it below the least-billed day so far,
# it passes the screen against TOU's points, and the trailing window would stay below TOU's bill
# even if the probe billed the worst day so far (docs/method.md, "Probes").
extends: model_predictive_prior.yaml
name: model_predictive_prior_probe
description: >-
  model_predictive_prior.yaml's controller with conservative probes: at most one day in 5, a whole-box plan of
  one Thompson-drawn member's bill, deployed where that member bills it $1 below the least-billed day, it passes
  the screen against TOU's points, and the trailing 100-day bill stays $2/day below the members' lowest estimate
  of TOU's even if the probe bills the worst day so far.
model_predictive:
  probe:
    plan: thompson              # a member's whole-box plan (least_seen_hour: the anchor with its least-varied hour redrawn)
    every_days: 5               # at most one probe day in 5
    window_days: 100            # the budget's window: the score's (score.window_days), so no trailing mean reaches TOU
    margin_usd: 2.0             # $/day the window's mean stays below TOU's, with the probe at the worst bill so far
    gain_usd: 1.0               # the drawn member must bill the probe $1 below the least-billed day
    sigma0: 0.3                 # CMA-ES's initial step of a probe's plan, from the anchor over the whole box (1.0 did no better on seeds 1-2)
    start: anchor               # CMA-ES's mean for a probe's plan: the anchor (random: a uniform draw in the box)
    backoff: 1.0                # every_days times this per probe since a bill last beat the anchor's (1: fixed)
  model_overrides:
    inputs: ranks               # the members read the points' order in the day (planning_model.yaml's inputs)
