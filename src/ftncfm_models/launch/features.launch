<launch>
  <!-- feature_node: the ComputeFeatures action, chunks on ~features, ~get_feature_chunk.
       roslaunch ftncfm_models features.launch
       then send a goal, e.g.
       rostopic pub -1 /feature_node/compute_features/goal ftncfm_msgs/ComputeFeaturesActionGoal \
         '{goal: {dataset_path: data/dataset.ftds, model_path: data/guide.ckpt}}'
       and fetch a chunk: rosservice call /feature_node/get_feature_chunk 0 -->
  <arg name="threads" default="1" />
  <arg name="chunk_size" default="256" />
  <arg name="config" default="$(find ftncfm_models)/config/feature.yaml" />
  <arg name="features" default="/feature_node/features" doc="where ~features goes" />
  <node pkg="ftncfm_models" type="feature_node" name="feature_node" output="screen"
        required="true">
    <rosparam command="load" file="$(arg config)" />
    <param name="threads" value="$(arg threads)" />
    <param name="chunk_size" value="$(arg chunk_size)" />
    <remap from="~features" to="$(arg features)" />
  </node>
</launch>
