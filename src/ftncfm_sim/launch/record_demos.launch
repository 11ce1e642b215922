<?xml version="1.0"?>
<!-- Starts the demonstration recorder: send it a RecordDemos goal (or run `ftncfm_record`). -->
<launch>
  <arg name="config" default="$(find ftncfm_sim)/config/record_demos.yaml"
       doc="YAML with every recorder parameter"/>
  <arg name="output_dir" default="$(env HOME)/.ros/ftncfm/demos" doc="default directory for recorded bags"/>
  <node pkg="ftncfm_sim" type="record_demos_node" name="record_demos" output="screen" required="true">
    <rosparam command="load" file="$(arg config)"/>
    <param name="default_output_dir" value="$(arg output_dir)"/>
  </node>
</launch>
