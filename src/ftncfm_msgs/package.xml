<?xml version="1.0"?>
<package format="3">
  <name>ftncfm_msgs</name>
  <version>0.1.0</version>
  <description>Messages, services and actions shared by the ftncfm nodes (the inter-node contract).</description>
  <maintainer email="dev@ftncfm.invalid">ftncfm developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
