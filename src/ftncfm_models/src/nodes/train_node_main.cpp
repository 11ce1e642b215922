// Training node: see train_node.h and config/train.yaml.
#include <ros/ros.h>

#include "ftncfm_models/train_node.h"
#include "ftncfm_ros/master_watch.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "train_node");
  ros::NodeHandle private_nh("~");
  try {
    ftncfm::models::TrainNode node(private_nh,
                                   ftncfm::models::TrainNodeParams::loadFromROS(private_nh));
    ros::spin();
  } catch (const std::exception& err) {
    ROS_FATAL_STREAM("train_node: " << err.what());
    return 1;
  }
  return ftncfm_ros::masterRestartExitStatus();  // non-zero: respawn brings it back
}
