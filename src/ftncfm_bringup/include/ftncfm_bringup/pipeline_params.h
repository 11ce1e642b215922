// PipelineOptions and StageActions from pipeline_node's private parameters (config/pipeline.yaml,
// one name per field); an unset parameter keeps the struct's default.
#pragma once

#include <ros/ros.h>

#include "ftncfm_bringup/pipeline_plan.h"
#include "ftncfm_bringup/pipeline_runner.h"

namespace ftncfm::bringup {

PipelineOptions loadPipelineOptions(const ros::NodeHandle& nh);
StageActions loadStageActions(const ros::NodeHandle& nh);

}  // namespace ftncfm::bringup
