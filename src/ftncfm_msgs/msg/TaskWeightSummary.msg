# embedding_node: each task's share of the sample weights, for rqt_plot and the rviz weight bars
# (`rostopic echo -p /embedding_node/task_weights`; arrays plot as `positive_share[0]`, ...).
Header header
string[] tasks            # task names, in the order of every array below
uint32[] samples          # real samples of the task that have features
uint32[] elites           # elites among them
float64[] weight_sum      # sum of the refined weights w_i (unitless)
float64[] positive_share  # sum of max(w_i, 0) over the task / over all tasks, in [0, 1]
float64[] mean_base_score # mean Score_base of the task's samples that have a record
