# Offline-Reverse-DAgger SAC: Reverse DAgger SAC started from the pretrained RLModule's weights.
extends: reverse_dagger_sac.yaml
name: offline_reverse_dagger_sac
kind: offline_reverse_dagger_sac
description: Reverse DAgger SAC (reverse_dagger_sac.yaml) from pretrain_sac's final weights (optimizer and alpha as in Offline-Online SAC).
init_from: results/pretrain_sac   # a finished pretrain run folder (rllib-office train ... --out)
