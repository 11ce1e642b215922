<?xml version="1.0"?>
<package format="3">
  <name>ftncfm_core</name>
  <version>0.1.0</version>
  <description>ROS-free hub of ftncfm: sample schema, data set cache, policy interface, models and training.</description>
  <maintainer email="dev@ftncfm.invalid">ftncfm developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <!-- Models and training (ftncfm_models): LibTorch from Debian's libtorch-dev. -->
  <depend>libtorch-dev</depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <depend>opencv</depend>
  <test_depend>rosunit</test_depend>
</package>
