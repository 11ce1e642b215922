// Distill worker node: see distill_worker.h and config/distill_worker.yaml.
#include <ros/ros.h>

#include "ftncfm_distill/distill_worker.h"
#include "ftncfm_ros/master_watch.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "distill_worker");
  ros::NodeHandle private_nh("~");
  try {
    ftncfm::distill::DistillWorker worker(
        private_nh, ftncfm::distill::DistillWorkerParams::loadFromROS(private_nh));
    ros::AsyncSpinner spinner(1);  // heartbeats keep flowing while run() distills
    spinner.start();
    worker.run();
  } catch (const std::exception& err) {
    ROS_FATAL_STREAM("distill_worker: " << err.what());
    return 1;
  }
  return ftncfm_ros::masterRestartExitStatus();  // non-zero: respawn brings it back
}
