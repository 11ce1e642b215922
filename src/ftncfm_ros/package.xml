<?xml version="1.0"?>
<package format="3">
  <name>ftncfm_ros</name>
  <version>0.1.0</version>
  <description>ROS glue shared by the ftncfm nodes: message conversions, latched status, long-job action server.</description>
  <maintainer email="dev@ftncfm.invalid">ftncfm developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>ftncfm_core</depend>
  <depend>ftncfm_msgs</depend>
  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <depend>sensor_msgs</depend>
  <depend>diagnostic_updater</depend>
  <depend>diagnostic_msgs</depend>
  <test_depend>rosunit</test_depend>
</package>
