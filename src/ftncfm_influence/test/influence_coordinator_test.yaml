# Coordinator settings of the node tests: the tiny job of influence_test_data (tinyJobParams).
chunk_size: 4
chunks_per_shard: 2
heartbeat_timeout: 1.0
no_worker_timeout: 20.0
retry_after: 0.2
lissa:
  power_iterations: 5
  power_batch_size: 16
