# influence_coordinator parameters (private namespace). Every InfluenceCoordinatorParams field, with
# unit and default. A ScoreInfluence goal field that is 0 falls back to the value here.

# --- LiSSA s_val = (H + d s I)^-1 g_val per task (docs/influence.md, "Parameters") -----------
lissa:
  depth: 50              # J, recursion steps per repeat (goal: depth)
  damping: 0.01          # d, dimensionless; the EFFECTIVE damping is d * scale (goal: damping)
  minibatch_size: 32     # samples per Hessian minibatch H_j (goal: minibatch)
  repeats: 1             # R, independent recursions averaged (goal: repeats)
  scale: 0.0             # s, Hessian-eigenvalue units; 0 = auto: scale_margin * lambda_max (goal: scale)
  scale_margin: 1.5      # auto scale margin over the power-iteration lambda_max
  power_iterations: 20   # steps of the eigenvalue estimate
  power_batch_size: 256  # samples the eigenvalue estimate probes
  hessian: gauss_newton  # gauss_newton (PSD, default) or exact (double backward)
  gauss_newton_jvp: forward_mode  # J v of the Gauss-Newton products: forward_mode (exact to rounding) | forward_difference (one plain forward pass) | central_difference (two)
  jvp_relative_step: 1.0e-5       # difference JVPs: the step moves the parameters by this fraction of their norm
  seed: 0                # every task uses seed (batch_tasks), or task t seed + t; the goal's seed replaces it
batch_tasks: true        # all tasks' s_val in one solve: shared minibatches and scale estimate, bitwise each task alone with seed

# --- scoring and shards ---------------------------------------------------------------------
chunk_size: 256          # samples per batched directional derivative: the global chunk grid
chunks_per_shard: 4      # shard size in chunks; the layout never depends on the number of workers
elite_fraction: 0.05     # elites: top 5 % of each task by Score_base, at least one
scoring_method: forward  # exact (double backward) | forward (forward-mode AD, exact to rounding, a third of the cost) | central_difference (approximate); workers score what the coordinator names
central_difference_step: 1.0e-4  # central_difference: step relative to the parameter scale

# --- workers --------------------------------------------------------------------------------
heartbeat_timeout: 5.0   # s without a heartbeat after which a worker's shard is reassigned
no_worker_timeout: 60.0  # s with open shards and no live worker before the goal is aborted
retry_after: 0.5         # s a worker waits before asking again when no shard is free
max_blob_piece_bytes: 8388608  # bytes, upper bound of one FetchBlob answer (8 MiB)
threads: 1               # torch threads of the coordinator (s_val)
