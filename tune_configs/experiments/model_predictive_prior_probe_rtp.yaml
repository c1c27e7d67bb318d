# model_predictive_prior_probe.yaml on the real-time-price office, with a prior pretrained for it:
# the shipped rllib_office/pretrained/pretrain_sac_rtp (SAC, 5 epochs on the rtp dataset), whose
# action bills below TOU's points on each of the catalogue's 20 price profiles.
extends: model_predictive_prior_probe.yaml
name: model_predictive_prior_probe_rtp
description: >-
  model_predictive_prior_probe.yaml's controller on officelearn-2021-rtp, its prior the shipped pretrain_sac_rtp
  bundle (SAC pretrained on the rtp dataset): rank members, a least-billed day per price profile, probes on a
  budget.
scenario: officelearn-2021-rtp
model_predictive:
  prior: pretrain_sac_rtp       # rllib_office/pretrained/pretrain_sac_rtp: its deterministic action per price profile
