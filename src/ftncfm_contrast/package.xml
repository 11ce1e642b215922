<?xml version="1.0"?>
<package format="3">
  <name>ftncfm_contrast</name>
  <version>0.1.0</version>
  <description>FT-NCFM stage 2, contrastive verification: instruction parsing, counterexample templates,
    simulator counterexamples and weight refinement.</description>
  <maintainer email="dev@ftncfm.invalid">ftncfm developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <!-- The weights-to-probabilities mapping the refinement shares with stage 3. -->
  <depend>ftncfm_core</depend>
  <!-- scene rebuild and counterexample rendering in the simulator -->
  <depend>ftncfm_sim</depend>
  <!-- stage 2's gradients: the guide model and the influence engine -->
  <depend>ftncfm_influence</depend>
  <depend>libtorch-dev</depend>
  <!-- contrast_node: the RefineWeights action, RenderCounterexample service, image topics -->
  <depend>ftncfm_msgs</depend>
  <depend>ftncfm_ros</depend>
  <depend>roscpp</depend>
  <depend>roslib</depend>
  <depend>actionlib</depend>
  <depend>sensor_msgs</depend>
  <!-- ftncfm_counterexample_figure writes its picture with OpenCV -->
  <depend>opencv</depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <!-- parse_json.h includes nlohmann/json.hpp -->
  <build_export_depend>nlohmann-json3-dev</build_export_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <!-- test_scene_rebuild ingests recorded episodes into a data set -->
  <test_depend>ftncfm_ingest</test_depend>
</package>
