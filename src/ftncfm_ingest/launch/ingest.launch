<launch>
  <!-- Ingest bags into the data set cache: roslaunch ftncfm_ingest ingest.launch bags:="[a.bag, b.bag]"
       or serve the IngestBags action (goals name bags and cache): ingest.launch serve_action:=true -->
  <arg name="bags" default="[]" />
  <arg name="serve_action" default="false" />
  <arg name="cache_path" default="$(env PWD)/data/dataset.ftds" />
  <arg name="keep_alive" default="false" />
  <node pkg="ftncfm_ingest" type="ingest_node" name="ingest" output="screen" required="true">
    <rosparam command="load" file="$(find ftncfm_ingest)/config/ingest.yaml" />
    <rosparam param="bag_paths" subst_value="true">$(arg bags)</rosparam>
    <param name="cache_path" value="$(arg cache_path)" />
    <param name="keep_alive" value="$(arg keep_alive)" />
    <param name="serve_action" value="$(arg serve_action)" />
  </node>
</launch>
