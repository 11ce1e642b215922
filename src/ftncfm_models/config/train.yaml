# train_node parameters (private namespace): the defaults of every TrainPolicy goal. Each name is
# the ftncfm_train flag of the same meaning (--max-steps <-> max_steps); a goal field left 0 falls
# back to the value here. Not parameters: seed (the goal's seed is used as given), and the paths
# (data set, checkpoint, training state, resume), which every goal names.

# The defaults are the recipe of record (docs/results.md, "Training settings"; docs/results/
# full_data.json "recipe"), so a coreset trained through this node uses it; the library's own
# defaults (training.h) are the starting points of docs/algorithm.md.

# --- optimizer: AdamW on all parameters ---------------------------------------------------------
lr: 5.0e-4               # learning rate (goal: learning_rate)
weight_decay: 1.0e-2     # AdamW decoupled weight decay
batch: 64                # samples per step; the training set size when smaller (goal: batch_size)
threads: 1               # torch threads (goal: threads)

# --- convergence rule (docs/algorithm.md): stop when the validation MSE has not fallen min_improvement below
# its reference for `patience` evaluations in a row, or at max_steps ---------------------------
eval_every: 100          # steps between validation losses (goal: eval_every)
patience: 20             # evaluations (goal: patience)
min_improvement: 0.01    # relative, 0.01 = 1 %
max_steps: 16000         # step cap (goal: max_steps)

# --- learning-rate decay at the end of training: at a plateau the rate is multiplied by
# lr_decay_factor and training goes on under the same rule, up to lr_decays times -------------
lr_decays: 1             # 0 = constant learning rate
lr_decay_factor: 0.1     # (0, 1)
lr_decay_latest_step: 12000  # steps: the first decay at the latest here (0 = at a plateau only)

# --- fixed budgets instead of the rule ----------------------------------------------------------
budget_steps: 0          # > 0: train exactly this many steps (goal: budget_steps)
guide_of: 0              # > 0: guide model, exactly guide_fraction x guide_of steps (goal: guide_of)
guide_fraction: 0.10     # guide budget as a fraction of the standard budget (goal: guide_fraction)

# --- data, reporting, training state -------------------------------------------------------------
augment_shift: 0         # pixels: random image shifts of up to this many in x and y (0 = off)
restore_best: false      # keep the weights of the best validation evaluation, not the last (a small set overfits early)
log_every: 50            # steps between ~training_progress messages (and log lines)
checkpoint_every: 200    # steps between training-state writes (0 = only at the end and on cancel)

# --- model architecture (ModelConfig, docs/models.md). Unset = ModelConfig's default in
# ftncfm_core/model_config.h (shown as of writing), so a changed default applies here too ---------
# image_encoder: film_keypoints   # film_keypoints | cnn_keypoints | cnn_patches
# image_size: 64                  # pixels, square network input (images are resized)
# cnn_channels: [16, 32, 32]      # one 3x3 conv + ReLU each
# cnn_strides: []                 # 1 or 2 per conv; [] = the encoder's default (model_config.h)
# coordinate_channels: true       # append x/y ramps to the RGB input
# keypoints: 16                   # keypoint encoders only
# film_condition: mean            # film_keypoints: mean | ordered (the word slots in order)
# d_model: 64                     # token width = size of e
# heads: 4
# layers: 2                       # Transformer encoder layers
# feedforward: 128
# dropout: 0.0
# max_tokens: 16                  # instruction words kept
# action_hidden: 128              # action head hidden width
