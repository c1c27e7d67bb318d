# Model-predictive control with a prior and probes that only ever swap two of the anchor's hours
# into an order of the points no real day has shown: model_predictive_prior_probe_swap.yaml's
# controller without Thompson's whole-box probes, so once every swap of the anchor has been
# billed, the probes stop until a cheaper day moves the anchor (docs/method.md, "Swaps into unseen
# orders"). The main job's model-predictive controller.
#   rllib-office train model_predictive_prior_probe_swap_only
extends: model_predictive_prior_probe_swap.yaml
name: model_predictive_prior_probe_swap_only
description: >-
  model_predictive_prior_probe_swap.yaml's controller whose probes are only the anchor with two hours swapped
  into an order of the points no real day showed (none once every swap of the anchor has been billed); a day
  billed $10 above the members' prediction refits them at once.
model_predictive:
  probe:
    plan: unseen_swap           # swaps into unseen orders only: no thompson plan once the anchor's 45 are billed
