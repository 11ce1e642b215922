<?xml version="1.0"?>
<package format="3">
  <name>ftncfm_influence</name>
  <version>0.1.0</version>
  <description>FT-NCFM stage 1, base influence: LiSSA (lissa/), the scoring job on the guide policy,
    and the influence coordinator and workers.</description>
  <maintainer email="dev@ftncfm.invalid">ftncfm developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>ftncfm_core</depend>
  <depend>ftncfm_msgs</depend>
  <depend>ftncfm_ros</depend>
  <depend>ftncfm_models</depend>
  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <depend>std_msgs</depend>
  <depend>libtorch-dev</depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-torch</test_depend>
  <test_depend>iproute2</test_depend>
</package>
