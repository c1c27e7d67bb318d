# A minute-long pretraining on the rtp_smoke dataset.
extends: pretrain_sac_rtp.yaml
name: pretrain_sac_rtp_smoke
pretrain:
  dataset: rtp_smoke   # offline_data/rtp_smoke (a sweep makes it if missing)
  epochs: 2
  updates_per_iteration: 20
  checkpoint_every_epochs: 1
