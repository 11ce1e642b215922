# train_node under test/train_node.test: the tiny model of test::tinyModelConfig(kFixtureModelWidth) (the
# test checks that the node's checkpoints have that architecture) and short reporting intervals.
image_size: 16
cnn_channels: [8, 16]
d_model: 16
heads: 2
layers: 1
feedforward: 32
action_hidden: 16
max_tokens: 6
batch: 16
lr: 1.0e-4     # the library default, which the test's reference run uses (config/train.yaml has the recipe)
eval_every: 10
log_every: 5
checkpoint_every: 0
threads: 1
