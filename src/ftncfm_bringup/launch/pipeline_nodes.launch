<launch>
  <!-- Every stage node of the pipeline that exists today, each waiting for goals on its action:
       the demonstration recorder, training and features, and stage 1 (coordinator + K workers).
       roslaunch ftncfm_bringup pipeline_nodes.launch workers:=2 threads:=1 -->
  <arg name="workers" default="2" doc="influence workers on this machine" />
  <arg name="threads" default="1" doc="torch threads per node" />
  <arg name="record" default="true" doc="start the recorder (needs MuJoCo rendering)" />
  <arg name="pinned_kernels" default="true"
       doc="AVX2 kernels in LibTorch, oneDNN and OpenBLAS: with one thread, another x86-64 machine with the same packages trains bit for bit the same weights (docs/models.md, Reproducibility; scripts/pinned_kernels.sh)" />

  <env if="$(arg pinned_kernels)" name="ATEN_CPU_CAPABILITY" value="avx2" />
  <env if="$(arg pinned_kernels)" name="ONEDNN_MAX_CPU_ISA" value="AVX2" />
  <env if="$(arg pinned_kernels)" name="OPENBLAS_CORETYPE" value="Haswell" />

  <include if="$(arg record)" file="$(find ftncfm_sim)/launch/record_demos.launch" />
  <include file="$(find ftncfm_models)/launch/train.launch">
    <arg name="threads" value="$(arg threads)" />
  </include>
  <include file="$(find ftncfm_models)/launch/features.launch" />
  <include file="$(find ftncfm_influence)/launch/influence.launch">
    <arg name="workers" value="$(arg workers)" />
  </include>
</launch>
