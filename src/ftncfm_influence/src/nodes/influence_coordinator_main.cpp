// Influence coordinator node: see influence_coordinator.h and config/influence_coordinator.yaml.
#include <ros/ros.h>

#include "ftncfm_core/job_files.h"
#include "ftncfm_influence/influence_coordinator.h"
#include "ftncfm_ros/master_watch.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "influence_coordinator");
  ftncfm::reportFileSizeLimitAsError();  // a file-size limit is an error naming the file
  ros::NodeHandle private_nh("~");
  try {
    ftncfm::influence::InfluenceCoordinator coordinator(
        private_nh, ftncfm::influence::InfluenceCoordinatorParams::loadFromROS(private_nh));
    ros::AsyncSpinner spinner(2);  // blob downloads do not hold up heartbeats and shard requests
    spinner.start();
    ros::waitForShutdown();
  } catch (const std::exception& err) {
    ROS_FATAL_STREAM("influence_coordinator: " << err.what());
    return 1;
  }
  return ftncfm_ros::masterRestartExitStatus();  // non-zero: respawn brings it back
}
