<?xml version="1.0"?>
<!-- A checkpoint in closed loop over ROS: sim_node (this package) and policy_node (ftncfm_models)
     in lockstep on sim time; one episode, then the launch ends (docs/closed_loop.md).
     roslaunch ftncfm_sim closed_loop.launch checkpoint:=$PWD/coreset.ckpt task:=push_red_cube_left_of_plate \
       seed:=1000000000 trace_csv:=$PWD/trace.csv results_jsonl:=$PWD/episodes.jsonl -->
<launch>
  <arg name="checkpoint" doc="PolicyModel checkpoint (full-data or coreset)"/>
  <arg name="task" default="reach_red_cube"/>
  <arg name="seed" default="1000000000"/>
  <arg name="max_steps" default="0"/>
  <arg name="image_width" default="128"/>
  <arg name="image_height" default="128"/>
  <arg name="lockstep" default="true"/>
  <arg name="threads" default="1" doc="torch threads of the policy"/>
  <arg name="policy_name" default="ros_policy"/>
  <arg name="trace_csv" default=""/>
  <arg name="results_jsonl" default=""/>
  <arg name="exit_when_done" default="true"/>
  <include file="$(find ftncfm_sim)/launch/sim.launch">
    <arg name="task" value="$(arg task)"/>
    <arg name="seed" value="$(arg seed)"/>
    <arg name="max_steps" value="$(arg max_steps)"/>
    <arg name="image_width" value="$(arg image_width)"/>
    <arg name="image_height" value="$(arg image_height)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="policy_name" value="$(arg policy_name)"/>
    <arg name="trace_csv" value="$(arg trace_csv)"/>
    <arg name="results_jsonl" value="$(arg results_jsonl)"/>
    <arg name="exit_when_done" value="$(arg exit_when_done)"/>
  </include>
  <include file="$(find ftncfm_models)/launch/policy.launch">
    <arg name="checkpoint" value="$(arg checkpoint)"/>
    <arg name="lockstep" value="$(arg lockstep)"/>
    <arg name="threads" value="$(arg threads)"/>
  </include>
</launch>
