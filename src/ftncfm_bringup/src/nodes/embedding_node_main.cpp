#include <ros/ros.h>

#include "ftncfm_bringup/embedding_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "embedding_node");
  ros::NodeHandle private_nh("~");
  try {
    ftncfm::bringup::EmbeddingNode node(private_nh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("embedding_node: %s", e.what());
    return 1;
  }
  return 0;
}
