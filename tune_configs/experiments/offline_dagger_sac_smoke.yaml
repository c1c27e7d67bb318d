# A minute-long Offline-DAgger SAC run from the smoke pretraining.
extends: dagger_sac_smoke.yaml
name: offline_dagger_sac_smoke
kind: offline_dagger_sac
description: dagger_sac_smoke from pretrain_sac_smoke's final weights.
init_from: results/pretrain_sac_smoke
