# pipeline_node parameters (private namespace): the whole pipeline of distill.launch
# (docs/pipeline.md). distill.launch sets the ones it has arguments for; the rest are here.

# --- input ---------------------------------------------------------------------------------------
bags: []                        # bag files and folders ([] = record the embedded demonstration set first)
record_tasks: []                # recording: benchmark tasks ([] = all nine)
record_episodes_per_task: 6     # recording: episodes per task (the `demo` set of ftncfm_record)
record_seed: 0                  # recording: first demonstration seed
image_topic: ""                 # "" = the ingest node's parameter (/camera/image_raw)
action_topic: ""                # "" = the ingest node's parameter (/action)
instruction_topic: ""           # "" = the ingest node's parameter (/instruction)
joint_state_topics: []          # [] = the ingest node's parameter ([/joint_states])

# --- what to make --------------------------------------------------------------------------------
output_dir: data/pipeline       # every stage's output and record (stages/<stage>.json) goes here
seed: 42                        # guide, influence, counterexamples, distillation, training
guide_standard_steps: 16000     # steps: the standard training budget the guide is a fraction of
guide_fraction: 0.10            # guide budget = guide_fraction x guide_standard_steps
elite_fraction: 0.05            # must equal the coordinator's elite_fraction (recorded in stage 1's key)
beta: 1.0                       # stage 2 tanh sharpness, >= 0
method: ftncfm                  # ftncfm | uniform_ncfm | random_weights | random | topk
weight_field: refined_weight    # base_score (stage 1) | refined_weight (stage 2)
ratio: 0.05                     # |D_synth| / |D_real| in samples, (0, 1]
distill_iterations: 0           # NCFM iteration cap (0 = the distill node's iterations)

# --- downstream policies (train_node's recipe, config/train.yaml) --------------------------------
downstream_max_steps: 0         # steps: cap of the convergence rule for coreset and random subset (0 = node's)
downstream_budget_steps: 0      # steps: > 0 trains exactly this many instead of the rule
random_subset: true             # also a random subset of the same ratio, same recipe
full_data: true                 # the full-data row
full_checkpoint: ""             # a full-data checkpoint to evaluate ("" = train it here)
full_max_steps: 0               # steps: its cap (0 = node's)
full_budget_steps: 0            # steps: > 0 trains exactly this many

# --- closed-loop evaluation (library evaluator, ftncfm_sim) --------------------------------------
evaluate: true
evaluation_tasks: []            # [] = every benchmark task
evaluation_episodes: 5          # per task and policy
evaluation_seed_base: 1000000000  # episode i uses seed_base + i (the development range)
evaluation_max_steps: 0         # > 0 caps every episode (steps at 10 Hz)

# --- node ----------------------------------------------------------------------------------------
exit_when_done: true            # false: stay up with the done status latched on ~status
server_timeout: 60.0            # s to wait for a stage node's action server
actions:                        # the stage nodes' actions
  record: /record_demos/record_demos
  ingest: /ingest/ingest_bags
  train: /train_node/train_policy
  influence: /influence_coordinator/score_influence
  contrast: /contrast_node/refine_weights
  distill: /distill_node/distill
