<?xml version="1.0"?>
<package format="3">
  <name>ftncfm_models</name>
  <version>0.1.0</version>
  <description>ftncfm's LibTorch models: the observation encoder Phi, the policy, training, the guide
    model and features; train_node and feature_node.</description>
  <maintainer email="dev@ftncfm.invalid">ftncfm developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>ftncfm_core</depend>
  <depend>ftncfm_msgs</depend>
  <depend>ftncfm_ros</depend>
  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <depend>sensor_msgs</depend>
  <depend>std_msgs</depend>
  <depend>libtorch-dev</depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-torch</test_depend>
</package>
