# A minute-long Offline-Reverse-DAgger SAC run from the smoke pretraining.
extends: reverse_dagger_sac_smoke.yaml
name: offline_reverse_dagger_sac_smoke
kind: offline_reverse_dagger_sac
description: reverse_dagger_sac_smoke from pretrain_sac_smoke's final weights.
init_from: results/pretrain_sac_smoke
