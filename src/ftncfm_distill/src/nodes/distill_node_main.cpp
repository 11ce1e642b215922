// Distillation node: see distill_node.h and config/distill.yaml.
#include <ros/ros.h>

#include "ftncfm_distill/distill_node.h"
#include "ftncfm_ros/master_watch.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "distill_node");
  ros::NodeHandle private_nh("~");
  try {
    ftncfm::distill::DistillNode node(private_nh,
                                      ftncfm::distill::DistillNodeParams::loadFromROS(private_nh));
    ros::spin();
  } catch (const std::exception& err) {
    ROS_FATAL_STREAM("distill_node: " << err.what());
    return 1;
  }
  return ftncfm_ros::masterRestartExitStatus();  // non-zero: respawn brings it back
}
