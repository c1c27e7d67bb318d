# A member of Reverse DAgger's online ensemble: the planning model's network and optimizer, with
# a short fit (it is refit every few dozen real days, K times). data_days and heldout_days here
# are placeholders: each fit takes all real days so far, and stops on its out-of-bag days.
extends: planning_model.yaml
data_days: 2                    # set per fit (the real days so far)
heldout_days: 1                 # set per fit (the member's out-of-bag days)
max_epochs: 150                 # per fit; a warm-started refit continues from the last weights
patience_epochs: 30             # stop when the out-of-bag loss has not improved for this many epochs
test_days: 1                    # unused: the ensemble's error is tracked on the run's newest real days
