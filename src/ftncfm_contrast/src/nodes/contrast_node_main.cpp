// Stage-2 node: see contrast_node.h and config/contrast.yaml.
#include <ros/ros.h>

#include "ftncfm_contrast/contrast_node.h"
#include "ftncfm_ros/master_watch.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "contrast_node");
  ros::NodeHandle private_nh("~");
  try {
    ftncfm::contrast::ContrastNode node(
        private_nh, ftncfm::contrast::ContrastNodeParams::loadFromROS(private_nh));
    ros::spin();
  } catch (const std::exception& err) {
    ROS_FATAL_STREAM("contrast_node: " << err.what());
    return 1;
  }
  return ftncfm_ros::masterRestartExitStatus();  // non-zero: respawn brings it back
}
