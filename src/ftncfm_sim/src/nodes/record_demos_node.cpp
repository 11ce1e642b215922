// Demonstration recorder node: see record_demos_server.h and config/record_demos.yaml.
#include <ros/ros.h>

#include "ftncfm_ros/master_watch.h"
#include "ftncfm_sim/record_demos_server.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "record_demos");
  ros::NodeHandle private_nh("~");
  try {
    ftncfm::sim::RecordDemosServer server(private_nh,
                                          ftncfm::sim::RecordDemosParams::loadFromROS(private_nh));
    ros::spin();
  } catch (const std::exception& err) {
    ROS_FATAL_STREAM("record_demos: " << err.what());
    return 1;
  }
  return ftncfm_ros::masterRestartExitStatus();  // non-zero: respawn brings it back
}
