<launch>
  <!-- contrast_node: stage 2, the RefineWeights action and the RenderCounterexample service
       (docs/counterexamples.md, "Node").
       roslaunch ftncfm_contrast contrast_node.launch dataset:=data/benchmark.ftds guide:=data/guide.ckpt
       then, e.g.
       rostopic pub -1 /contrast_node/refine_weights/goal ftncfm_msgs/RefineWeightsActionGoal \
         '{goal: {influence_path: data/influence.json, output_path: data/refined.json}}'
       and watch rviz's Image displays on /contrast_node/original and /contrast_node/counterexample. -->
  <arg name="dataset" default="" doc="data set cache of goals that name none, and of the service" />
  <arg name="guide" default="" doc="guide checkpoint of goals that name none, and of the service" />
  <arg name="output" default="" doc="refined records file of goals that name none" />
  <arg name="beta" default="1.0" />
  <arg name="threads" default="1" />
  <arg name="config" default="$(find ftncfm_contrast)/config/contrast.yaml" />
  <arg name="influence_records" default="/influence_coordinator/records"
       doc="stage-1 InfluenceRecordArray topic of goals without influence_path" />
  <node pkg="ftncfm_contrast" type="contrast_node" name="contrast_node" output="screen" required="true">
    <rosparam command="load" file="$(arg config)" />
    <param name="dataset_path" value="$(arg dataset)" />
    <param name="model_path" value="$(arg guide)" />
    <param name="output_path" value="$(arg output)" />
    <param name="beta" value="$(arg beta)" />
    <param name="threads" value="$(arg threads)" />
    <remap from="~influence_records" to="$(arg influence_records)" />
  </node>
</launch>
