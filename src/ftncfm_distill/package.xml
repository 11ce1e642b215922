<?xml version="1.0"?>
<package format="3">
  <name>ftncfm_distill</name>
  <version>0.1.0</version>
  <description>Influence-weighted NCFM distillation into a synthetic coreset and its export as a ROS bag.</description>
  <maintainer email="dev@ftncfm.invalid">ftncfm developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>ftncfm_core</depend>
  <depend>ftncfm_msgs</depend>
</package>
