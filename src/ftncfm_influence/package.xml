<?xml version="1.0"?>
<package format="3">
  <name>ftncfm_influence</name>
  <version>0.1.0</version>
  <description>FT-NCFM stage 0 and 1: bag ingest into the data set cache, and base influence (LiSSA).</description>
  <maintainer email="dev@ftncfm.invalid">ftncfm developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>ftncfm_core</depend>
  <depend>ftncfm_msgs</depend>
  <depend>ftncfm_ros</depend>
  <depend>roscpp</depend>
  <depend>rosbag</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>libopencv-dev</depend>
  <depend>nlohmann-json-dev</depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
</package>
