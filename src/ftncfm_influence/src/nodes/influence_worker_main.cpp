// Influence worker node: see influence_worker.h and config/influence_worker.yaml.
#include <ros/ros.h>

#include "ftncfm_core/job_files.h"
#include "ftncfm_influence/influence_worker.h"
#include "ftncfm_ros/master_watch.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "influence_worker");
  ftncfm::reportFileSizeLimitAsError();  // a file-size limit is an error naming the file
  ros::NodeHandle private_nh("~");
  try {
    ftncfm::influence::InfluenceWorker worker(
        private_nh, ftncfm::influence::InfluenceWorkerParams::loadFromROS(private_nh));
    ros::AsyncSpinner spinner(1);  // heartbeats keep flowing while run() scores
    spinner.start();
    worker.run();
  } catch (const std::exception& err) {
    ROS_FATAL_STREAM("influence_worker: " << err.what());
    return 1;
  }
  return ftncfm_ros::masterRestartExitStatus();  // non-zero: respawn brings it back
}
