<?xml version="1.0"?>
<!-- The benchmark as a robot on ROS: one episode of a task and seed, on sim time (/clock).
     roslaunch ftncfm_sim sim.launch task:=pick_ball_into_bowl seed:=1000000003
     With a policy: closed_loop.launch (docs/closed_loop.md). -->
<launch>
  <arg name="config" default="$(find ftncfm_sim)/config/sim_node.yaml" doc="YAML with every sim_node parameter"/>
  <arg name="task" default="reach_red_cube"/>
  <arg name="seed" default="1000000000" doc="scene seed (evaluation seeds start at 1000000000)"/>
  <arg name="max_steps" default="0" doc="0 = the task's cap"/>
  <arg name="image_width" default="128"/>
  <arg name="image_height" default="128"/>
  <arg name="lockstep" default="true"/>
  <arg name="policy_name" default="ros_policy"/>
  <arg name="trace_csv" default="" doc="per-step trace CSV (ftncfm_evaluate --trace-csv format)"/>
  <arg name="results_jsonl" default="" doc="result line appended here"/>
  <arg name="exit_when_done" default="true"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="ftncfm_sim" type="sim_node" name="sim_node" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="task" value="$(arg task)"/>
    <param name="seed" type="str" value="$(arg seed)"/>
    <param name="max_steps" value="$(arg max_steps)"/>
    <param name="image_width" value="$(arg image_width)"/>
    <param name="image_height" value="$(arg image_height)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="policy_name" value="$(arg policy_name)"/>
    <param name="trace_csv" value="$(arg trace_csv)"/>
    <param name="results_jsonl" value="$(arg results_jsonl)"/>
    <param name="exit_when_done" value="$(arg exit_when_done)"/>
  </node>
</launch>
