# distill_node parameters (private namespace): the defaults of every Distill goal. Each name is the
# ftncfm_distill flag of the same meaning (synthetic_batch <-> --synthetic-batch); a goal field left
# empty / 0 falls back to the value here. Not parameters: the data set, weights, output folder and
# checkpoint, which every goal names. docs/distill.md explains each; docs/algorithm.md the defaults.

# --- what to make ------------------------------------------------------------------------------
method: ftncfm           # ftncfm | uniform_ncfm | random_weights | random | topk
ratio: 0.05              # |D_synth| / |D_real|, (0, 1]: the CLI default (a Distill goal always names its ratio)
seed: 42                 # every random choice (a goal's seed is used unless use_node_seed)
guide_path: ""           # guide checkpoint (the frozen feature network) when a goal names none
weight_field: base_score # base_score (stage 1) | refined_weight (stage 2)
gamma: 0.05              # uniform floor of the weights-to-probabilities mapping, [0, 1]
probability_mapping: clip # weights to p per task: clip (max(w, 0)) | shift_min (w - min) | softmax
temperature: 1.0         # softmax only, > 0, in units of the task's weight std (docs/algorithm.md)
independent_tasks: false # true: each task distilled on its own (own psi, seed, plateau rule);
                         # needed by distill_workers, and the result is then the same wherever
                         # each task ran

# --- compute -----------------------------------------------------------------------------------
threads: 1               # torch threads
device: cpu              # cpu | cuda | cuda:N
feature_chunk: 256       # samples per forward pass of the frozen feature network

# --- stopping ----------------------------------------------------------------------------------
iterations: 1000         # minmax iteration cap
plateau_window: 100      # iterations per loss window mean; 0 = no plateau rule
plateau_patience: 3      # windows without plateau_min_improvement before stopping
plateau_min_improvement: 0.01  # relative improvement of a window mean over the best

# --- the loss and psi (docs/algorithm.md, Stage 3) ---------------------------------------------
alpha: 0.5               # amplitude term weight
beta: 0.5                # phase term weight
frequencies: 1024        # K frequencies per iteration
frequency_scale: 1.0     # t = scale * psi(noise)
psi_norm: layer_norm     # layer_norm | batch_norm
psi_lr: 0.01             # SGD ascent on psi
psi_momentum: 0.9
psi_schedule: cosine     # constant | cosine | step

# --- the synthetic set ---------------------------------------------------------------------------
synthetic_batch: 32      # synthetic samples per task per iteration (cost independent of the ratio)
real_side: sampled       # sampled (minibatches drawn by p; the default, docs/distill.md) | weighted (p inside the average over all N)
real_batch: 256          # samples per task per iteration, sampled only
init: real_by_p          # real_by_p | gaussian
init_noise_std: 0.2      # gaussian only: image noise std around 0.5
synthetic_lr: 0.001      # AdamW descent on the synthetic tensors (0.01 painted noise: docs/lab-log.md, 2)
standardized_lr: true    # states/actions step lr x their per-dimension std over the task's real samples (false: raw units)
synthetic_schedule: cosine  # constant | cosine | step
synthesize_images: true  # false: every synthetic image stays its init's (the descent changes the rest)
synthesize_states: true  # false: states stay their init's
synthesize_actions: true # false: actions stay their init's (kRealByP: the expert's recorded labels)
checkpoint_every: 100    # iterations between NCFM checkpoints (also at the end and on cancel)

# --- node only -----------------------------------------------------------------------------------
weights_topic_timeout: 10.0  # s a use_weights_topic goal waits for the first InfluenceRecordArray
# Distill workers (docs/distill.md, "Distill workers"): with distill_workers true the tasks of a
# goal go to distill_worker nodes (launch/distill_workers.launch, on this or other machines)
# instead of running in this node; needs independent_tasks: true.
distill_workers: false
heartbeat_timeout: 10.0      # s without a worker's heartbeat before its task is reassigned
no_worker_timeout: 60.0      # s without any live worker while tasks are open: the goal aborts
retry_after: 0.5             # s a worker waits when no task is free
max_blob_piece_bytes: 8388608  # upper bound of one FetchBlob answer (8 MiB)
