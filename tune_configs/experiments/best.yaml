# The suite's best controller on officelearn-2021 (issue 25's frontier, docs/frontier.md): the
# main job's model-predictive controller with the shipped pretrained prior and probes that swap
# two of the best day's hours into an order no day showed (model_predictive_prior_probe_swap_only).
# Over 1,000 real days, seeds 0-4: data cost 0 in every seed, regret $2,143 / $4,945 / $2,510 /
# $3,401 / $3,414 against GP's $12,545 (mean, docs/results/practitioner), within 0.1% of the
# oracle over its last 100 days (docs/method.md, "Swaps only"). It needs no pretraining run: its
# prior is shipped (rllib_office/pretrained/pretrain_sac). On the other offices the frontier has
# other winners: CMA-ES on the mixed office, GP or the redraw recipe with the rtp prior on
# real-time prices (docs/frontier.md). The best SAC controller for the future-work goal is
# offline_reverse_dagger_sac_screened.yaml.
#   rllib-office train best --out results/best
extends: model_predictive_prior_probe_swap_only.yaml
name: best
description: >-
  The suite's best controller on officelearn-2021: model-predictive with the shipped pretrained prior and probes
  that swap two of the best day's hours into an order no real day showed (model_predictive_prior_probe_swap_only).
