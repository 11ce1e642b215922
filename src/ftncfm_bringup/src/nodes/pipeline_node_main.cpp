// pipeline_node: the whole FT-NCFM pipeline over the stage nodes' actions (docs/pipeline.md);
// parameters in config/pipeline.yaml.
#include <ros/ros.h>

#include <cstdio>

#include "ftncfm_bringup/pipeline_params.h"
#include "ftncfm_bringup/pipeline_runner.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "pipeline");
  ros::NodeHandle private_nh("~");
  ros::AsyncSpinner spinner(1);  // the latched status answers subscribers while stages run
  spinner.start();
  const bool exit_when_done = private_nh.param("exit_when_done", true);
  int exit_code = 1;
  try {
    ftncfm::bringup::PipelineRunner runner(private_nh, ftncfm::bringup::loadPipelineOptions(private_nh),
                                           ftncfm::bringup::loadStageActions(private_nh));
    const auto outcome = runner.run();
    if (!outcome.table.empty()) std::printf("\n%s\n", outcome.table.c_str());
    std::fflush(stdout);
    exit_code = 0;
  } catch (const std::exception& err) {
    ROS_ERROR("pipeline failed: %s", err.what());
  }
  if (!exit_when_done) ros::waitForShutdown();
  ros::shutdown();
  return exit_code;
}
