<?xml version="1.0"?>
<package format="3">
  <name>ftncfm_ingest</name>
  <version>0.1.0</version>
  <description>Recorded demonstration bags into ftncfm data sets (file and live): bag reading, stream
    sync, episodes, tasks, validation split; the ingest node, CLI and bench.</description>
  <maintainer email="dev@ftncfm.invalid">ftncfm developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>ftncfm_core</depend>
  <depend>ftncfm_msgs</depend>
  <depend>ftncfm_ros</depend>
  <!-- the IngestBags action (~serve_action) -->
  <depend>actionlib</depend>
  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <!-- ShapeShifter: the synthetic bag writer records a damaged message for the fault tests -->
  <depend>topic_tools</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <!-- object poses on /tf (tf2_msgs/TFMessage), looked up per sample with tf2::BufferCore -->
  <depend>geometry_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_msgs</depend>
  <!-- live mode: ~finish_recording -->
  <depend>std_srvs</depend>
  <depend>opencv</depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
</package>
