# Offline-Reverse-DAgger SAC with model-screened exploration: the best controller for the
# future-work goal (issue 15: data cost 0 in every seed, then cheap early days, then near the
# oracle by day 1,000), as measured in the future_work sweep (docs/results.md, 7 controllers x 5
# seeds x 2,000 days, officelearn-2021): with the unscreened one the only controllers there with
# data cost 0 in every seed (5 of 5), and of the two the lower regret over the first 1,000 days
# ($18,633 +- 1,180). It does not reach the other two goals (CMA-ES is cheaper over days 100-249;
# no controller is within 2% of the oracle by day 1,000 in every seed). The future_work sweeps'
# screened arm.
#   rllib-office train offline_reverse_dagger_sac_screened --out results/ords   # needs results/pretrain_sac
#   rllib-office train offline_reverse_dagger_sac_screened --out results/ords_noisy --set scenario=officelearn-2021-noisy
# Any of the offices (officelearn-2021, -noisy, mixed-office, -rtp: the ensemble bills each day at
# its own tariff); on the rtp office start it from the pretraining on the rtp dataset, as the
# harder_offices sweep does: --set init_from=results/pretrain_sac_rtp (pretrain_sac_rtp.yaml).
# Measured on the noisy and rtp offices too, 5 seeds each (docs/offices.md; future_work_rtp.yaml).
extends: offline_reverse_dagger_sac.yaml
name: offline_reverse_dagger_sac_screened
description: Offline-Reverse-DAgger SAC with model-screened exploration (8 candidates a day), 2,000 real days.
init_from: results/pretrain_sac   # a finished pretrain run folder (rllib-office train pretrain_sac --out results/pretrain_sac)
online:
  real_days: 2000
ensemble:
  screen_candidates: 8
