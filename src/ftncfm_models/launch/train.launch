<launch>
  <!-- train_node: the TrainPolicy action (docs/models.md, "Training node").
       roslaunch ftncfm_models train.launch threads:=2
       then send a goal, e.g.
       rostopic pub -1 /train_node/train_policy/goal ftncfm_msgs/TrainPolicyActionGoal \
         '{goal: {dataset_path: data/dataset.ftds, checkpoint_path: data/policy.ckpt, seed: 1}}'
       and watch the loss: rostopic echo -p /train_node/training_progress/train_loss -->
  <arg name="threads" default="1" />
  <arg name="config" default="$(find ftncfm_models)/config/train.yaml" />
  <arg name="training_progress" default="/train_node/training_progress" doc="where ~training_progress goes" />
  <node pkg="ftncfm_models" type="train_node" name="train_node" output="screen" required="true">
    <rosparam command="load" file="$(arg config)" />
    <param name="threads" value="$(arg threads)" />
    <remap from="~training_progress" to="$(arg training_progress)" />
  </node>
</launch>
