# Model-predictive control with a prior, probes that redraw what the members cannot see, and a
# refit on surprise: model_predictive_prior_probe.yaml's controller, where a due probe is the drawn
# member's whole-box plan where it passes its gain gate and the screen (tried on every due day),
# else, 20 days after the last probe, the anchor with its least-varied hour redrawn; and a day
# billed $10 above the members' mean prediction of it refits the ensemble at once
# (docs/method.md, "Redraws and a refit on surprise").
extends: model_predictive_prior_probe.yaml
name: model_predictive_prior_probe_redraw
description: >-
  model_predictive_prior_probe.yaml's controller, its probes Thompson's whole-box plan where it passes,
  else (20 days after the last probe) the anchor with its least-varied hour redrawn; a day billed $10
  above the members' prediction refits them at once.
model_predictive:
  refit_on_surprise_usd: 10.0   # a day billed $10 above the members' mean prediction refits them at once (null: on schedule)
  probe:
    plan: thompson_else_least_seen_hour   # thompson's plan where it passes its gate and the screen, else the redraw
    redraw_after_days: 20       # the least-seen hour redrawn only 20 days after the last probe
