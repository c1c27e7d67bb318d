# A seconds-long planning model for smoke runs: fewer days and epochs, the same model.
extends: planning_model.yaml
data_days: 100
heldout_days: 30
max_epochs: 300
patience_epochs: 100
test_days: 200
