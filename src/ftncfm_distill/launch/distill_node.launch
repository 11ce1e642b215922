<launch>
  <!-- distill_node: the Distill action (docs/distill.md, "Distillation node").
       roslaunch ftncfm_distill distill_node.launch guide:=data/guide.ckpt
       then send a goal, e.g.
       rostopic pub -1 /distill_node/distill/goal ftncfm_msgs/DistillActionGoal \
         '{goal: {dataset_path: data/benchmark.ftds, weights_path: data/influence.json,
                  output_dir: data/coreset_5pct, use_node_seed: true}}'
       and watch the loss: rostopic echo -p /distill_node/distill_progress/loss -->
  <arg name="threads" default="1" />
  <arg name="guide" default="" doc="default guide checkpoint of goals that name none" />
  <arg name="config" default="$(find ftncfm_distill)/config/distill.yaml" />
  <arg name="influence_records" default="/influence_coordinator/records"
       doc="InfluenceRecordArray topic of use_weights_topic goals" />
  <arg name="distill_progress" default="/distill_node/distill_progress" />
  <arg name="workers" default="0"
       doc="distill_worker nodes to start beside the node (0: tasks run in the node itself)" />
  <node pkg="ftncfm_distill" type="distill_node" name="distill_node" output="screen" required="true">
    <rosparam command="load" file="$(arg config)" />
    <param name="threads" value="$(arg threads)" />
    <param name="guide_path" value="$(arg guide)" />
    <remap from="~influence_records" to="$(arg influence_records)" />
    <remap from="~distill_progress" to="$(arg distill_progress)" />
    <param if="$(eval workers > 0)" name="distill_workers" value="true" />
    <param if="$(eval workers > 0)" name="independent_tasks" value="true" />
  </node>
  <include if="$(eval workers > 0)" file="$(find ftncfm_distill)/launch/distill_workers.launch">
    <arg name="count" value="$(arg workers)" />
    <arg name="threads" value="$(arg threads)" />
  </include>
</launch>
