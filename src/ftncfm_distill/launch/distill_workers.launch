<launch>
  <!-- `count` distill_worker nodes, distill_worker_<count> .. distill_worker_1, for a distill_node
       with distill_workers: true. roslaunch has no loops: this file starts one worker and includes
       itself with count - 1. Run it on another machine (ROS_MASTER_URI / ROS_IP set there) to add
       workers: docs/distill.md, "Distill workers". -->
  <arg name="count" />
  <arg name="coordinator" default="/distill_node" />
  <arg name="work_root" default="" />  <!-- "" = each worker's default $ROS_HOME/ftncfm_distill/<id> -->
  <arg name="prefix" default="distill_worker" />  <!-- node names: <prefix>_<k> -->
  <arg name="config" default="$(find ftncfm_distill)/config/distill_worker.yaml" />
  <arg name="threads" default="1" />
  <group if="$(eval count > 0)">
    <node pkg="ftncfm_distill" type="distill_worker" name="$(arg prefix)_$(arg count)"
          output="screen" respawn="false">
      <rosparam command="load" file="$(arg config)" />
      <param name="coordinator" value="$(arg coordinator)" />
      <param name="threads" value="$(arg threads)" />
      <param if="$(eval work_root != '')" name="work_dir"
             value="$(arg work_root)/$(arg prefix)_$(arg count)" />
    </node>
    <include file="$(find ftncfm_distill)/launch/distill_workers.launch">
      <arg name="count" value="$(eval count - 1)" />
      <arg name="coordinator" value="$(arg coordinator)" />
      <arg name="work_root" value="$(arg work_root)" />
      <arg name="prefix" value="$(arg prefix)" />
      <arg name="config" value="$(arg config)" />
      <arg name="threads" value="$(arg threads)" />
    </include>
  </group>
</launch>
