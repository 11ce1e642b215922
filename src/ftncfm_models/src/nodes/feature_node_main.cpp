// Feature node: see feature_node.h and config/feature.yaml.
#include <ros/ros.h>

#include "ftncfm_models/feature_node.h"
#include "ftncfm_ros/master_watch.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "feature_node");
  ros::NodeHandle private_nh("~");
  try {
    ftncfm::models::FeatureNode node(private_nh,
                                     ftncfm::models::FeatureNodeParams::loadFromROS(private_nh));
    ros::spin();
  } catch (const std::exception& err) {
    ROS_FATAL_STREAM("feature_node: " << err.what());
    return 1;
  }
  return ftncfm_ros::masterRestartExitStatus();  // non-zero: respawn brings it back
}
