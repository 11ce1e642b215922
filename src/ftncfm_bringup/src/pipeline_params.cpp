#include "ftncfm_bringup/pipeline_params.h"

#include <stdexcept>

namespace ftncfm::bringup {
namespace {

// ROS has no unsigned or 64-bit integer parameters: read int, refuse negatives by name.
template <class Unsigned>
void readUnsigned(const ros::NodeHandle& nh, const std::string& name, Unsigned& value) {
  int read = 0;
  if (!nh.getParam(name, read)) return;
  if (read < 0) {
    throw std::invalid_argument("parameter " + nh.resolveName(name) + " must be >= 0, got " +
                                std::to_string(read));
  }
  value = static_cast<Unsigned>(read);
}

}  // namespace

PipelineOptions loadPipelineOptions(const ros::NodeHandle& nh) {
  PipelineOptions o;
  nh.getParam("bags", o.bags);
  nh.getParam("record_tasks", o.record_tasks);
  readUnsigned(nh, "record_episodes_per_task", o.record_episodes_per_task);
  readUnsigned(nh, "record_seed", o.record_seed);
  nh.getParam("image_topic", o.image_topic);
  nh.getParam("action_topic", o.action_topic);
  nh.getParam("instruction_topic", o.instruction_topic);
  nh.getParam("joint_state_topics", o.joint_state_topics);
  nh.getParam("output_dir", o.output_dir);
  readUnsigned(nh, "seed", o.seed);
  readUnsigned(nh, "guide_standard_steps", o.guide_standard_steps);
  nh.getParam("guide_fraction", o.guide_fraction);
  nh.getParam("elite_fraction", o.elite_fraction);
  nh.getParam("beta", o.beta);
  nh.getParam("method", o.method);
  nh.getParam("weight_field", o.weight_field);
  nh.getParam("ratio", o.ratio);
  readUnsigned(nh, "distill_iterations", o.distill_iterations);
  readUnsigned(nh, "downstream_max_steps", o.downstream_max_steps);
  readUnsigned(nh, "downstream_budget_steps", o.downstream_budget_steps);
  nh.getParam("random_subset", o.random_subset);
  nh.getParam("full_data", o.full_data);
  nh.getParam("full_checkpoint", o.full_checkpoint);
  readUnsigned(nh, "full_max_steps", o.full_max_steps);
  readUnsigned(nh, "full_budget_steps", o.full_budget_steps);
  nh.getParam("evaluate", o.evaluate);
  nh.getParam("evaluation_tasks", o.evaluation_tasks);
  readUnsigned(nh, "evaluation_episodes", o.evaluation_episodes);
  readUnsigned(nh, "evaluation_seed_base", o.evaluation_seed_base);
  readUnsigned(nh, "evaluation_max_steps", o.evaluation_max_steps);
  return o;
}

StageActions loadStageActions(const ros::NodeHandle& nh) {
  StageActions a;
  nh.getParam("actions/record", a.record);
  nh.getParam("actions/ingest", a.ingest);
  nh.getParam("actions/train", a.train);
  nh.getParam("actions/influence", a.influence);
  nh.getParam("actions/contrast", a.contrast);
  nh.getParam("actions/distill", a.distill);
  nh.getParam("server_timeout", a.server_timeout_s);
  return a;
}

}  // namespace ftncfm::bringup
