# distill_worker settings of the worker rostests: one thread (as the one-process reference) and a
# quick heartbeat, so a crash is noticed within the node's heartbeat_timeout.
threads: 1
heartbeat_rate: 10.0
poll_period: 0.2
