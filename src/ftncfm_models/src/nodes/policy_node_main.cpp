// Policy node: see policy_node.h and config/policy_node.yaml.
#include <ros/ros.h>

#include "ftncfm_models/policy_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "policy_node");
  ros::NodeHandle nh, private_nh("~");
  try {
    ftncfm::models::PolicyNode node(nh,
                                    ftncfm::models::PolicyNodeParams::loadFromROS(private_nh));
    ros::spin();
  } catch (const std::exception& err) {
    ROS_FATAL_STREAM("policy_node: " << err.what());
    return 1;
  }
  return 0;
}
