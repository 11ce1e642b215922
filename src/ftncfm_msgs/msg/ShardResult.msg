# Scores of one shard, sent by the worker that scored it (SubmitShard).
string worker_id
string job_id
uint32 shard_id
float64[] scores      # Score_base per sample, aligned with the assignment's sample_indices (unitless)
float64 seconds       # wall time the worker spent scoring (excluding blob downloads)
