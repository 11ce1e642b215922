# distill_worker parameters (private namespace). Every DistillWorkerParams field, with unit and
# default. The coreset does not depend on which worker ran which task when every worker uses the
# same threads and device as the others (and as a one-process run it is compared with).
worker_id: ""                 # "" = the node's name
coordinator: /distill_node    # namespace of distill_node's request_task, submit_task, fetch_blob, heartbeats
work_dir: ""                  # blob cache and task checkpoints; "" = $ROS_HOME/ftncfm_distill/<worker_id>
threads: 1                    # torch threads while distilling
device: cpu                   # cpu | cuda | cuda:N
heartbeat_rate: 5.0           # Hz, heartbeats on <coordinator>/heartbeats (idle or busy)
poll_period: 0.5              # s between attempts while the coordinator is unreachable
blob_piece_bytes: 4194304     # bytes asked per FetchBlob call (4 MiB)
# Fault injection for tests and demos only:
die_after_iterations: 0       # > 0: exit abruptly after this many iterations of a task (mid-task crash)
iteration_delay: 0.0          # s slept after every iteration (a slow machine)
