# pretrain_cal_ql on the rtp dataset (one price profile per variant), evaluated on officelearn-2021-rtp.
extends: pretrain_cal_ql.yaml
name: pretrain_cal_ql_rtp
description: Cal-QL trained offline on tune_configs/datasets/rtp.yaml's dataset (varied price profiles).
scenario: officelearn-2021-rtp  # the spaces of the data, and the office its policy is evaluated on
pretrain:
  dataset: rtp     # offline_data/rtp: rllib-office dataset generate rtp (a sweep makes it if missing)
