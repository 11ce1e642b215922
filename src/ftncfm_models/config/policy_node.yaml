# policy_node parameters (private namespace). Every parameter, its unit and default (policy_node.h;
# docs/closed_loop.md). No resize parameter: the model resizes any camera frame to its input with
# the one resize ingest made its training images with (ftncfm_core image_resize.h), as
# ftncfm_evaluate does, so the same frame gives the same action in process and over ROS.
checkpoint: ""                        # PolicyModel checkpoint (full-data or coreset); required
image_topic: /camera/image_raw        # sensor_msgs/Image, rgb8 or bgr8, any size
joint_states_topic: /joint_states     # sensor_msgs/JointState; the state by name, in the checkpoint's order
instruction_topic: /instruction       # std_msgs/String, latched
action_topic: /action                 # sensor_msgs/Joy (axes = the checkpoint's action space), the recorder's topic
lockstep: true                        # true: one action per observation stamp, stamped like it; false: act at the control rate
control_rate_hz: 0.0                  # not lockstep: acting rate [Hz]; 0 = the checkpoint's control rate
threads: 1                            # torch intra-op threads, default 1
max_pending: 16                       # unmatched images / joint states kept per stream, default 16
