# ingest_node parameters (private namespace). Every IngestParams field, with unit and default.
# The same names work on the command line: ftncfm_ingest -o CACHE --NAME VALUE ... BAG...

# --- input ---------------------------------------------------------------------------------
bag_paths: []                      # list of bag files, any number, read in this order
cache_path: data/dataset.ftds      # node only: where the data set cache is written
keep_alive: false                  # node only: stay up after the ingest (status stays latched)
mode: files                        # node only: files (read bag_paths) | live (record the topics below, then ingest the recording)
live_bag: data/live.bag            # node only, live: the recording; its basename is the samples' bag id (as in file mode)
idle_timeout_s: 5.0                # node only, live: wall s without a message (after the first) that end the recording; 0 = only ~finish_recording
live_queue_size: 1000              # node only, live: subscriber queue per topic (messages)
serve_action: false                # node only: true = no run at start; serve the IngestBags action ~ingest_bags until shutdown

# --- topics ("" = not recorded) -------------------------------------------------------------
image_topic: /camera/image_raw                        # sensor_msgs/Image (rgb8, bgr8, rgba8, bgra8, mono8)
compressed_image_topic: /camera/image_raw/compressed  # sensor_msgs/CompressedImage, used when no raw image
joint_state_topics: [/joint_states]                   # sensor_msgs/JointState publishers, merged by joint name
action_topic: /action                                 # sensor_msgs/Joy (axes), std_msgs/Float{32,64}MultiArray, or any type with action_fields
instruction_topic: /instruction                       # std_msgs/String; bags without it: instruction_mapping_file, instruction
task_topic: /task                                     # std_msgs/String, optional
scene_spec_topic: /scene_spec                         # std_msgs/String JSON, optional (makes samples rebuildable)
episode_topic: /episode                               # std_msgs/String "start k" / "end k success|failure"
tf_topic: /tf                                         # tf2_msgs/TFMessage object poses, optional (each sample's scene state)
world_frame: world                                    # tf frame whose children are the objects

# --- state and action -----------------------------------------------------------------------
joint_names: []                    # joints of the state, by name across all joint_state_topics;
                                   # [] = every joint of the first episode, in order of appearance
state_topic: ""                    # any type (e.g. control_msgs/JointTrajectoryControllerState, PoseStamped,
                                   # Odometry): the state is its numbers at state_fields; replaces joint_state_topics
state_fields: []                   # dotted paths, e.g. [actual.positions] or [pose.position, pose.orientation];
                                   # names are the paths (actual.positions[0], ...), which joint_names may select
action_source: topic               # topic | derive (action = (s_{t+1} - s_t) * rate) | auto (topic if recorded)
action_names: []                   # names of the action topic's entries ([] = a0, a1, ...; e.g. [vx, vy, vz, gripper])
action_fields: []                  # dotted paths of the action's numbers in any type (e.g. [twist.linear, twist.angular.z]);
                                   # [] = axes of a sensor_msgs/Joy, data of a Float{32,64}MultiArray
derived_action_joints: []          # joints whose velocity is the derived action ([] = all state joints)

# --- synchronization ------------------------------------------------------------------------
action_rate_hz: 10.0               # Hz; one sample per step of a grid at this rate, from the first action
state_sync: linear                 # nearest | linear (interpolation of joint positions)
sync_tolerance_s: 0.05             # s; a stream counts at a step only with data this close (else the step is dropped)

# --- images ---------------------------------------------------------------------------------
image_width: 64                    # px; the model's input size (0 and 0 keep the recorded size)
image_height: 64                   # px

# --- episodes and tasks ---------------------------------------------------------------------
segmentation: per_bag              # per_bag (one bag = one episode) | markers (episode_topic) | time_gap
episode_gap_s: 1.0                 # s; time_gap: a silence longer than this starts a new episode
drop_failed_episodes: true         # leave out episodes whose end marker says failure
task_source: auto                  # auto (task topic, else mapping file if given, else normalized
                                   # instruction) | topic | mapping | instruction | fixed
task_mapping_file: ""              # JSON object {"instruction text": "task id"}; keys are normalized
fixed_task: ""                     # task_source fixed: the task of every episode
instruction_mapping_file: ""       # bags without an instruction: JSON {"bag basename": "instruction"}
instruction: ""                    # bags without an instruction (and no entry in the mapping file): this text

# --- validation split and bad input ---------------------------------------------------------
validation_fraction: 0.1           # fraction of each task's episodes held out (whole episodes)
seed: 0                            # seeds the choice of validation episodes
on_bad_episode: fail               # fail (stop with the error) | skip (leave it out, report why)
