<?xml version="1.0"?>
<!-- policy_node: a checkpoint on live topics (docs/closed_loop.md).
     roslaunch ftncfm_models policy.launch checkpoint:=$PWD/policy.ckpt lockstep:=false -->
<launch>
  <arg name="checkpoint" doc="PolicyModel checkpoint (full-data or coreset)"/>
  <arg name="config" default="$(find ftncfm_models)/config/policy_node.yaml"/>
  <arg name="lockstep" default="true"/>
  <arg name="threads" default="1"/>
  <node pkg="ftncfm_models" type="policy_node" name="policy_node" output="screen">
    <rosparam command="load" file="$(arg config)"/>
    <param name="checkpoint" value="$(arg checkpoint)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="threads" value="$(arg threads)"/>
  </node>
</launch>
