# Liveness of one worker (influence_worker, distill_worker), published at its heartbeat_rate on <coordinator>/heartbeats, idle or busy.
# The coordinator reassigns a shard whose worker sent none for heartbeat_timeout seconds.
uint8 IDLE=0
uint8 FETCHING=1      # downloading the data set / checkpoint blobs of its shard
uint8 SCORING=2       # influence_worker: scoring its shard
uint8 DISTILLING=3    # distill_worker: distilling its task (chunks count iterations)
Header header
string worker_id
uint8 state
string job_id         # job of the shard it holds ("" when idle)
uint32 shard_id       # shard (influence) or task index (distill)
uint32 chunks_done    # chunks of the shard finished so far
uint32 chunks_total
