# sim_node parameters (private namespace). Every parameter, its unit and default (sim_node.h;
# docs/closed_loop.md). One episode per run: the scene of `task` and `seed`.
task: reach_red_cube      # benchmark task (ftncfm_evaluate's task names), default reach_red_cube
seed: "1000000000"        # scene seed; evaluation seeds start at 1000000000 (text or int), default 1000000000
max_steps: 0              # > 0 ends the episode after at most this many steps; 0 = the task's cap
image_width: 128          # rendered camera width [px], default 128 (ftncfm_evaluate --width)
image_height: 128         # rendered camera height [px], default 128 (ftncfm_evaluate --height)
render_backend: auto      # auto (EGL, then OSMesa; env FTNCFM_GL_BACKEND overrides) | egl | osmesa
lockstep: true            # true: step only on the action stamped like the current observation; false: free-running
start_time: 1.0           # sim time of step 0 [s] (> 0: a zero /clock means "no time yet"), default 1.0
action_timeout: 60.0      # lockstep: wall seconds to wait for one step's action before failing, default 60
connect_timeout: 60.0     # lockstep: wall seconds to wait for the policy to connect, default 60
real_time_factor: 1.0     # free-running: sim seconds per wall second, default 1
policy_name: ros_policy   # label of the policy in the trace and the result, default ros_policy
trace_csv: ""             # "" = none; else the per-step trace (the format of ftncfm_evaluate --trace-csv)
results_jsonl: ""         # "" = none; else the episode's result line is appended (ftncfm_evaluate --results-jsonl format)
exit_when_done: true      # true: the node exits after the episode (ending closed_loop.launch); false: stays up
