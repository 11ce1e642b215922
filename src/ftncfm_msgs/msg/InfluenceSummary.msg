# Summary of one finished Stage 1 (base influence) run; latched on <coordinator>/summary.
Header header
string dataset_id
string model_id
string output_path
uint32 samples            # samples scored (each exactly once)
uint32 tasks
uint32 elites
float64 mean_score        # over all scored samples (unitless, Score_base)
float64 min_score
float64 max_score
uint32 workers            # distinct workers whose results were used
uint32 shards
uint32 shards_reassigned  # shard (re)assignments after a worker timed out
float64 seconds           # wall time of the whole job
