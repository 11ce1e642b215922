<?xml version="1.0"?>
<package format="3">
  <name>ftncfm_distill</name>
  <version>0.1.0</version>
  <description>Influence-weighted NCFM distillation into a synthetic coreset and its export as a ROS bag.</description>
  <maintainer email="dev@ftncfm.invalid">ftncfm developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <!-- ftncfm_coreset: data sets, the coreset bag (ingest's sample-bag writer), the guide model. -->
  <depend>ftncfm_core</depend>
  <depend>ftncfm_ingest</depend>
  <depend>ftncfm_models</depend>
  <!-- distill_node: the Distill action, progress topic, weights from stage 1's records topic. -->
  <depend>ftncfm_msgs</depend>
  <depend>ftncfm_ros</depend>
  <depend>ftncfm_influence</depend>
  <depend>roscpp</depend>
  <depend>actionlib</depend>
  <!-- The ROS-free distillation library (LibTorch from Debian's libtorch-dev). -->
  <depend>libtorch-dev</depend>
  <build_depend>nlohmann-json3-dev</build_depend>
  <!-- ftncfm_coreset_montage draws and writes its picture with OpenCV. -->
  <depend>opencv</depend>
  <!-- The bench runs src/tools/ncfm_reference.py on Debian's python3-torch. -->
  <exec_depend>python3-torch</exec_depend>
  <test_depend>rosunit</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-torch</test_depend>
</package>
