<?xml version="1.0"?>
<package format="3">
  <name>ftncfm_core</name>
  <version>0.1.0</version>
  <description>ROS-free, Torch-free hub of ftncfm: sample schema, data set and cache, progress, policy
    interface, image transform, checksum, bag layout; shared test fixtures (test_support/).</description>
  <maintainer email="dev@ftncfm.invalid">ftncfm developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>opencv</depend>
  <test_depend>rosunit</test_depend>
</package>
