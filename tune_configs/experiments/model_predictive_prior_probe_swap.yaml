# Model-predictive control with a prior and probes that swap two of the anchor's hours into an
# order of the points no real day has shown: model_predictive_prior_probe.yaml's controller, where
# a due probe is the anchor with two hours' points swapped (of the swaps into unseen orders, the
# one the lowest member bills least first, the first that passes the screen), else Thompson's
# whole-box plan; a day billed $10 above the members' prediction refits them at once.
# docs/method.md, "Swaps into unseen orders".
#   rllib-office train model_predictive_prior_probe_swap
extends: model_predictive_prior_probe.yaml
name: model_predictive_prior_probe_swap
description: >-
  model_predictive_prior_probe.yaml's controller, its probes the anchor with two hours swapped into an
  order of the points no real day showed where one passes the screen, else Thompson's whole-box plan; a
  day billed $10 above the members' prediction refits them at once.
model_predictive:
  probe:
    plan: unseen_swap_else_thompson   # a swap into an unseen order where one passes the screen, else thompson's plan
  refit_on_surprise_usd: 10.0   # a day billed $10 above the members' mean prediction refits them at once (null: on schedule)
