<launch>
  <!-- `count` influence_worker nodes, influence_worker_<count> .. influence_worker_1. roslaunch has no
       loops: this file starts one worker and includes itself with count - 1. Run it on another
       machine (with ROS_MASTER_URI / ROS_IP set there) to add workers: docs/influence.md. -->
  <arg name="count" />
  <arg name="coordinator" default="/influence_coordinator" />
  <arg name="work_root" default="" />  <!-- "" = each worker's default $ROS_HOME/ftncfm_influence/<id> -->
  <arg name="prefix" default="influence_worker" />  <!-- node names: <prefix>_<k> -->
  <arg name="config" default="$(find ftncfm_influence)/config/influence_worker.yaml" />
  <arg name="threads" default="1" />
  <group if="$(eval count > 0)">
    <node pkg="ftncfm_influence" type="influence_worker" name="$(arg prefix)_$(arg count)"
          output="screen" respawn="false">
      <rosparam command="load" file="$(arg config)" />
      <param name="coordinator" value="$(arg coordinator)" />
      <param name="threads" value="$(arg threads)" />
      <param if="$(eval work_root != '')" name="work_dir"
             value="$(arg work_root)/$(arg prefix)_$(arg count)" />
    </node>
    <include file="$(find ftncfm_influence)/launch/influence_workers.launch">
      <arg name="count" value="$(eval count - 1)" />
      <arg name="coordinator" value="$(arg coordinator)" />
      <arg name="work_root" value="$(arg work_root)" />
      <arg name="prefix" value="$(arg prefix)" />
      <arg name="config" value="$(arg config)" />
      <arg name="threads" value="$(arg threads)" />
    </include>
  </group>
</launch>
