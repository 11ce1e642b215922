// Simulator node: see sim_node.h and config/sim_node.yaml.
#include <ros/ros.h>

#include "ftncfm_sim/sim_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "sim_node");
  ros::NodeHandle nh, private_nh("~");
  ros::AsyncSpinner spinner(1);  // actions arrive while run() blocks
  spinner.start();
  try {
    const ftncfm::sim::SimNodeParams params = ftncfm::sim::SimNodeParams::loadFromROS(private_nh);
    ftncfm::sim::SimNode node(nh, private_nh, params);
    const ftncfm::sim::EpisodeResult result = node.run();
    ROS_INFO_STREAM("sim_node: " << result.task << " seed " << result.seed << ": "
                                 << (result.success ? "success" : "failure") << " in "
                                 << result.steps << " steps");
    if (!params.exit_when_done) ros::waitForShutdown();
  } catch (const std::exception& err) {
    ROS_FATAL_STREAM("sim_node: " << err.what());
    return 1;
  }
  return 0;
}
