<?xml version="1.0"?>
<package format="3">
  <name>ftncfm_sim</name>
  <version>0.1.0</version>
  <description>ftncfm's simulated tabletop benchmark (MuJoCo): scenes from specs, tasks, experts,
    headless rendering, closed-loop evaluation; the scene side of contrastive verification.</description>
  <maintainer email="dev@ftncfm.invalid">ftncfm developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>ftncfm_core</depend>
  <depend>ftncfm_msgs</depend>
  <depend>ftncfm_ros</depend>
  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>actionlib</depend>
  <depend>sensor_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>std_msgs</depend>
  <depend>tf2_msgs</depend>
  <depend>rosgraph_msgs</depend>
  <build_depend>nlohmann-json</build_depend>
  <depend>libmujoco-dev</depend>
  <!-- ftncfm_evaluate runs trained checkpoints (ftncfm_models, LibTorch). -->
  <depend>ftncfm_models</depend>
  <depend>libtorch-dev</depend>
  <depend>opencv</depend>
  <depend>libegl-dev</depend>
  <depend>libosmesa6-dev</depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
</package>
