<launch>
  <!-- Stage 1 and stage 3 on two hosts under one ROS master (docs/machines.md): the influence
       coordinator on the master host; K influence workers, distill_node and its distill workers on
       the worker host, started there over SSH by roslaunch. The defaults are config/machines.yaml;
       for real hosts copy that file, edit it and run
         roslaunch ftncfm_bringup machines.launch $(rosrun ftncfm_bringup machines_args.py my_machines.yaml)
       then send goals as with influence.launch and distill_node.launch. -->
  <arg name="master_address" default="localhost" doc="host of roscore and the influence coordinator" />
  <arg name="master_user" default="" doc="SSH user there; '' = yours" />
  <arg name="master_ssh_port" default="22" />
  <arg name="master_env_loader" default="" doc="scripts/env_loader.sh on that host; '' = its path here" />
  <arg name="master_ros_ip" default="" doc="address its nodes advertise; '' = source of its route to the master" />
  <arg name="worker_address" default="192.168.1.20" doc="host of the influence workers and distill_node" />
  <arg name="worker_user" default="" />
  <arg name="worker_ssh_port" default="22" />
  <arg name="worker_env_loader" default="" doc="scripts/env_loader.sh on that host; '' = its path here" />
  <arg name="worker_ros_ip" default="" />
  <arg name="influence_workers" default="2" doc="K influence_worker nodes on the worker host" />
  <arg name="distill_workers" default="0" doc="distill_worker nodes beside distill_node (0: tasks run in the node)" />
  <arg name="threads" default="1" doc="torch threads per node" />
  <arg name="influence_overrides" default="" doc="a YAML of influence_coordinator parameters loaded over its config" />

  <!-- roslaunch runs env-loader over SSH on the remote host, so the path must exist there. -->
  <arg name="env_loader_here" value="$(dirname)/../scripts/env_loader.sh" />
  <arg name="master_loader" value="$(eval master_env_loader or env_loader_here)" />
  <arg name="worker_loader" value="$(eval worker_env_loader or env_loader_here)" />

  <!-- A default machine holds for every node after it, included files too, until the next one. -->
  <machine name="master_host" default="true" address="$(arg master_address)"
           user="$(arg master_user)" ssh-port="$(arg master_ssh_port)"
           env-loader="$(arg master_loader) --ros-ip=$(arg master_ros_ip)" />
  <include file="$(find ftncfm_influence)/launch/influence.launch">
    <arg name="workers" value="0" />
    <arg name="threads" value="$(arg threads)" />
  </include>
  <rosparam if="$(eval influence_overrides != '')" command="load" ns="influence_coordinator"
            file="$(arg influence_overrides)" />

  <machine name="worker_host" default="true" address="$(arg worker_address)"
           user="$(arg worker_user)" ssh-port="$(arg worker_ssh_port)"
           env-loader="$(arg worker_loader) --ros-ip=$(arg worker_ros_ip)" />
  <include file="$(find ftncfm_influence)/launch/influence_workers.launch">
    <arg name="count" value="$(arg influence_workers)" />
    <arg name="threads" value="$(arg threads)" />
  </include>
  <include file="$(find ftncfm_distill)/launch/distill_node.launch">
    <arg name="threads" value="$(arg threads)" />
    <arg name="workers" value="$(arg distill_workers)" />
  </include>
</launch>
