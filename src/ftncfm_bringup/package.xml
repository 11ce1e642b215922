<?xml version="1.0"?>
<package format="3">
  <name>ftncfm_bringup</name>
  <version>0.1.0</version>
  <description>Launch files, YAML configs, rviz config and integration rostests of the ftncfm pipeline.</description>
  <maintainer email="dev@ftncfm.invalid">ftncfm developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <!-- pipeline_node: actionlib clients of every stage node, the library evaluator -->
  <depend>ftncfm_core</depend>
  <depend>ftncfm_msgs</depend>
  <depend>ftncfm_ros</depend>
  <depend>ftncfm_ingest</depend>
  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <!-- embedding_node (rviz): clouds, bars; PCA with Eigen -->
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <build_depend>eigen</build_depend>
  <exec_depend>rviz</exec_depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <exec_depend>ftncfm_contrast</exec_depend>
  <exec_depend>ftncfm_distill</exec_depend>
  <depend>ftncfm_sim</depend>
  <depend>ftncfm_models</depend>
  <exec_depend>ftncfm_influence</exec_depend>
  <exec_depend>roslaunch</exec_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
  <!-- scripts/check_recipe.py reads config/train.yaml -->
  <test_depend>python3-yaml</test_depend>
</package>
