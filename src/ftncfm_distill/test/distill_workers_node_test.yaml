# distill_node with distill workers, for distill_workers.test and distill_worker_faults.test (on
# top of distill_node_test.yaml's small sizes).
distill_workers: true
independent_tasks: true
heartbeat_timeout: 1.5
no_worker_timeout: 60.0
retry_after: 0.2
