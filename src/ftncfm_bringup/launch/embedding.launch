<launch>
  <!-- The feature embedding in rviz (docs/rviz.md): embedding_node on the pipeline's topics and
       rviz with the shipped config. demo:=true shows a generated scene instead (no pipeline). -->
  <arg name="demo" default="false" />
  <arg name="rviz" default="true" />
  <arg name="real_features" default="/feature_node/features" doc="FeatureChunk of the real samples" />
  <arg name="feature_service" default="/feature_node/get_feature_chunk" doc="fetches the chunks a late subscriber missed" />
  <arg name="records" default="/contrast_node/records" doc="InfluenceRecordArray (refined; /influence_coordinator/records for stage 1)" />
  <arg name="synthetic_features" default="/coreset_features/features" doc="FeatureChunk of the coreset's synthetic samples" />

  <node if="$(arg demo)" pkg="ftncfm_bringup" type="embedding_demo_scene.py" name="embedding_demo" />
  <node pkg="ftncfm_bringup" type="embedding_node" name="embedding_node" output="screen">
    <param if="$(arg demo)" name="feature_service" value="" />
    <param unless="$(arg demo)" name="feature_service" value="$(arg feature_service)" />
    <remap if="$(arg demo)" from="~real_features" to="/embedding_demo/features" />
    <remap if="$(arg demo)" from="~records" to="/embedding_demo/records" />
    <remap if="$(arg demo)" from="~synthetic_features" to="/embedding_demo/synthetic_features" />
    <remap unless="$(arg demo)" from="~real_features" to="$(arg real_features)" />
    <remap unless="$(arg demo)" from="~records" to="$(arg records)" />
    <remap unless="$(arg demo)" from="~synthetic_features" to="$(arg synthetic_features)" />
  </node>
  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find ftncfm_bringup)/rviz/embedding.rviz" />
</launch>
