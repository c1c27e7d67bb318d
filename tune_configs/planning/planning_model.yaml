# The planning model (docs/method.md, "The protocol"): points -> each hour's energy of the mean
# worker, fit on random days of the target office. Every hyperparameter lives here.
scenario: officelearn-2021      # the target ("real") office whose days it is fit on
scenario_overrides: {}
seed: 0                         # the random days' draw, the split and the initial weights
data_days: 1000                 # real days it is fit on (they count toward data cost)
heldout_days: 256               # of those days, held out to pick the epoch with the lowest loss
hidden: 32                      # units per hidden layer
layers: 4                       # hidden layers
activation: relu
inputs: points                  # the network reads the points (ranks: their order in the day; points_and_ranks: both)
lr: 1.0e-3                      # Adam
weight_decay: 1.0e-3            # the L2 weight (Adam's weight_decay adds weight_decay * w to the gradient)
max_epochs: 10000
batch_size: 128                 # minibatch of training days per step
patience_epochs: 1000           # stop when the held-out loss has not improved for this many epochs
test_days: 2000                 # fresh simulator days to report its error on (never training data)
torch_threads: 1                # a 4x32 MLP: a second thread only adds synchronisation (70x slower on a busy 2-core box)
