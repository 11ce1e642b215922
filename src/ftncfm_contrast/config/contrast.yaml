# contrast_node parameters (private namespace): the defaults of every RefineWeights goal. Each name
# is the ftncfm_contrast flag of the same meaning (counterexamples_per_elite <->
# --counterexamples-per-elite); a goal field left empty / 0 falls back to the value here.
# docs/counterexamples.md explains each; SPEC "Stage 2" the formula.

# --- inputs and output (a goal may name its own) ------------------------------------------------
dataset_path: ""         # data set cache (from ingest); also what ~render_counterexample renders from
model_path: ""           # guide checkpoint (stage 1's); g_test, Score_i and Score_c use it
output_path: ""          # refined records file (the stage-1 format with the stage-2 fields filled)
lexicon_dir: ""          # parser data files; "" = the installed share/ftncfm_contrast/data
records_topic_timeout: 10.0  # s a goal without influence_path waits for ~influence_records

# --- refinement (SPEC: w = Score_base (1 + tanh(beta delta)), delta = (Score_i - Score_c) / sigma) -
beta: 1.0                # tanh sharpness, >= 0 (0: w = Score_base)
normalize_delta: true    # sigma = RMS of (Score_i - Score_c) over the elites; false: sigma = 1
gamma: 0.05              # uniform floor of the per-task probabilities, [0, 1]

# --- counterexamples -----------------------------------------------------------------------------
templates: []            # scene templates to try, in order; [] = the parse's order. Known:
                         # substitution, scale, position, color, twin
counterexamples_per_elite: 1  # Score_c is the mean over this many valid counterexamples
language_counterexamples: auto  # auto: swapped instruction only where no scene spec exists;
                                # always; never
seed: 0                  # placements and substitutes (each elite draws from seed and its id)
scale_up: 2.5            # size scaling factor up (the paper's "large factor")
scale_down: 0.4          # size scaling factor down
min_displacement: 0.08   # m: position change moves the key object at least this far
clearance: 0.02          # m: free space around a placed or enlarged object's footprint
placement_tries: 500     # random candidate places of position and twin
attempts: 3              # variants (and seeds) tried per template before the next template

# --- validation on the simulator (counterexample_validation.h) ----------------------------------
action_threshold: 0.05   # m/s: the expert's action in V' must differ from the recorded A by more
gripper_threshold: 1.0   # gripper command difference that contradicts A (open vs closed is 2)
reproduce_tolerance: 0.02          # m/s: expert phases this close to A on the unmodified scene are
gripper_reproduce_tolerance: 0.5   # the ones it may have been in (and this close in gripper command)
max_penetration: 0.005   # m: deepest contact allowed for a changed body
settle_steps: 3          # control periods settled (arm held, A's gripper command) before the checks

# --- compute -------------------------------------------------------------------------------------
render_backend: auto     # auto (EGL, then OSMesa) | egl | osmesa
render_width: 128        # px: the camera resolution the bags were recorded at (before ingest's
render_height: 128       # resize); counterexamples render at it, then resize as ingest did
threads: 1               # torch threads
chunk_size: 64           # counterexamples per batched gradient dot product
publish_images: true     # ~original / ~counterexample (sensor_msgs/Image) while a goal runs
