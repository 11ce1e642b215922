# influence_worker parameters (private namespace). Every InfluenceWorkerParams field, with unit
# and default.
worker_id: ""                         # "" = the node's name (appears in every InfluenceRecord it scores)
coordinator: /influence_coordinator   # namespace of the coordinator's services and heartbeat topic
work_dir: ""                          # blob cache; "" = $ROS_HOME/ftncfm_influence/<worker_id> (~/.ros/...)
threads: 1                            # torch threads while scoring (bitwise-equal scores need equal values)
heartbeat_rate: 5.0                   # Hz, heartbeats on <coordinator>/heartbeats (idle or busy)
poll_period: 0.5                      # s between attempts while the coordinator is unreachable
blob_piece_bytes: 4194304             # bytes asked per FetchBlob call (4 MiB)
# Fault injection for tests and demos only:
die_after_chunks: 0                   # > 0: exit abruptly after this many chunks of a shard (mid-shard crash)
chunk_delay: 0.0                      # s slept after every chunk (a slow machine)
