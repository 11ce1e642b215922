<launch>
  <!-- The whole FT-NCFM pipeline over ROS (docs/pipeline.md): every stage node, and pipeline_node
       driving them through their actions. With no arguments it records the embedded demonstration
       set and runs it end to end:
         roslaunch ftncfm_bringup distill.launch
         roslaunch ftncfm_bringup distill.launch bags:="[/data/run1.bag, /data/more_bags]" ratio:=0.1
       Progress: rostopic echo /pipeline/status ; a rerun skips the stages whose outputs are current. -->
  <arg name="bags" default="[]" doc="bag files and folders; [] = record the embedded demo set" />
  <arg name="image_topic" default="" doc="'' = ingest's default /camera/image_raw" />
  <arg name="action_topic" default="" doc="'' = ingest's default /action" />
  <arg name="instruction_topic" default="" doc="'' = ingest's default /instruction" />
  <arg name="joint_state_topics" default="[]" doc="[] = ingest's default [/joint_states]" />
  <arg name="ratio" default="" doc="|D_synth| / |D_real| in samples; '' = the YAML's (pipeline.yaml 0.05, make demo's pipeline_demo.yaml)" />
  <arg name="workers" default="2" doc="K influence workers beside the coordinator" />
  <arg name="elite_fraction" default="0.05" doc="stage-1 elites: top fraction per task" />
  <arg name="beta" default="1.0" doc="stage-2 tanh sharpness" />
  <arg name="method" default="ftncfm" doc="ftncfm | uniform_ncfm | random_weights | random | topk" />
  <arg name="output_dir" default="$(env PWD)/data/pipeline" />
  <arg name="seed" default="42" doc="guide, influence, counterexamples, distillation, training" />
  <arg name="record_seed" default="0" doc="first demonstration seed of the embedded set" />
  <arg name="exit_when_done" default="true" />
  <arg name="threads" default="1" doc="torch threads per node" />
  <arg name="config" default="$(find ftncfm_bringup)/config/pipeline.yaml" doc="pipeline_node's YAML" />
  <arg name="overrides" default="" doc="a YAML of pipeline_node parameters loaded over config (make demo: config/pipeline_demo.yaml)" />
  <arg name="pinned_kernels" default="true" doc="AVX2 kernels (docs/models.md, Reproducibility)" />

  <env if="$(arg pinned_kernels)" name="ATEN_CPU_CAPABILITY" value="avx2" />
  <env if="$(arg pinned_kernels)" name="ONEDNN_MAX_CPU_ISA" value="AVX2" />
  <env if="$(arg pinned_kernels)" name="OPENBLAS_CORETYPE" value="Haswell" />

  <include file="$(find ftncfm_sim)/launch/record_demos.launch">
    <arg name="output_dir" value="$(arg output_dir)/demos" />
  </include>
  <include file="$(find ftncfm_ingest)/launch/ingest.launch">
    <arg name="serve_action" value="true" />
  </include>
  <include file="$(find ftncfm_models)/launch/train.launch">
    <arg name="threads" value="$(arg threads)" />
  </include>
  <include file="$(find ftncfm_influence)/launch/influence.launch">
    <arg name="workers" value="$(arg workers)" />
    <arg name="threads" value="$(arg threads)" />
  </include>
  <param name="influence_coordinator/elite_fraction" value="$(arg elite_fraction)" />
  <!-- stage-1 records reach contrast_node over the coordinator's latched ~records -->
  <include file="$(find ftncfm_contrast)/launch/contrast_node.launch">
    <arg name="beta" value="$(arg beta)" />
    <arg name="threads" value="$(arg threads)" />
    <arg name="influence_records" value="/influence_coordinator/records" />
  </include>
  <!-- the refined weights reach distill_node over contrast_node's latched ~records -->
  <include file="$(find ftncfm_distill)/launch/distill_node.launch">
    <arg name="threads" value="$(arg threads)" />
    <arg name="influence_records" value="/contrast_node/records" />
  </include>

  <node pkg="ftncfm_bringup" type="pipeline_node" name="pipeline" output="screen" required="true">
    <rosparam command="load" file="$(arg config)" />
    <rosparam if="$(eval overrides != '')" command="load" file="$(arg overrides)" />
    <rosparam param="bags" subst_value="true">$(arg bags)</rosparam>
    <rosparam param="joint_state_topics" subst_value="true">$(arg joint_state_topics)</rosparam>
    <param name="image_topic" value="$(arg image_topic)" />
    <param name="action_topic" value="$(arg action_topic)" />
    <param name="instruction_topic" value="$(arg instruction_topic)" />
    <param if="$(eval ratio != '')" name="ratio" value="$(arg ratio)" />
    <param name="elite_fraction" value="$(arg elite_fraction)" />
    <param name="beta" value="$(arg beta)" />
    <param name="method" value="$(arg method)" />
    <param name="output_dir" value="$(arg output_dir)" />
    <param name="seed" value="$(arg seed)" />
    <param name="record_seed" value="$(arg record_seed)" />
    <param name="exit_when_done" value="$(arg exit_when_done)" />
  </node>
</launch>
