# Small sizes for the node test (the fixture data set has 36 training samples in 2 tasks).
frequencies: 64
threads: 1
plateau_window: 0
checkpoint_every: 5
weights_topic_timeout: 20.0
