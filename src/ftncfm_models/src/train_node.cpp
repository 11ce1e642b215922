#include "ftncfm_models/train_node.h"

#include <ftncfm_msgs/TrainingProgress.h>

#include <cmath>
#include <filesystem>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "ftncfm_ros/conversions.h"
#include "ftncfm_ros/parameter.h"

namespace ftncfm::models {
namespace {

std::string defaultStatePath(const std::string& checkpoint_path) {
  return checkpoint_path + ".state";
}

}  // namespace

TrainNodeParams TrainNodeParams::loadFromROS(const ros::NodeHandle& nh) {
  TrainNodeParams p;
  p.defaults.config.print_progress = false;  // the node logs progress itself
  // A list parameter is the option's comma-separated text ("8,16").
  ftncfm_ros::loadTextParameters(
      nh, trainingOptionNames(),
      [&p](const std::string& name, const std::vector<std::string>& values) {
        std::string text;
        for (const std::string& v : values) text += (text.empty() ? "" : ",") + v;
        setTrainingOption(p.defaults, name, text);
      });
  p.defaults.resolved();  // reject bad defaults at start-up, not at the first goal
  return p;
}

TrainingJobSpec trainingJobSpec(const ftncfm_msgs::TrainPolicyGoal& goal,
                                const TrainingRunOptions& defaults) {
  TrainingJobSpec spec;
  spec.dataset_path = goal.dataset_path;
  spec.checkpoint_path = goal.checkpoint_path;
  spec.options = defaults;
  TrainingConfig& c = spec.options.config;
  c.seed = goal.seed;
  if (goal.max_steps > 0) c.max_steps = goal.max_steps;
  if (goal.learning_rate > 0) c.learning_rate = goal.learning_rate;
  if (goal.learning_rate < 0) throw std::invalid_argument("goal learning_rate must not be < 0");
  if (goal.batch_size > 0) c.batch_size = static_cast<int>(goal.batch_size);
  if (goal.threads > 0) c.threads = static_cast<int>(goal.threads);
  if (goal.eval_every > 0) c.eval_every = goal.eval_every;
  if (goal.patience > 0) c.patience = static_cast<int>(goal.patience);
  if (goal.budget_steps > 0) c.budget_steps = goal.budget_steps;
  if (goal.guide_of > 0) spec.options.guide_of = goal.guide_of;
  if (goal.guide_fraction > 0) spec.options.guide_fraction = goal.guide_fraction;
  c.checkpoint_path =
      goal.state_path.empty() ? defaultStatePath(goal.checkpoint_path) : goal.state_path;
  c.resume_from = goal.resume_from;
  spec.subset_indices.assign(goal.subset_indices.begin(), goal.subset_indices.end());
  for (const auto& id : goal.subset_ids) spec.subset_ids.push_back(ftncfm_ros::fromRos(id));
  spec.validation_dataset_path = goal.validation_dataset_path;
  return spec;
}

TrainNode::TrainNode(ros::NodeHandle& private_nh, TrainNodeParams params)
    : params_(std::move(params)),
      progress_pub_(private_nh.advertise<ftncfm_msgs::TrainingProgress>("training_progress", 100)),
      server_(private_nh, "train_policy",
              [this](const auto& goal, const auto& progress, const auto& cancel) {
                return run(goal, progress, cancel);
              }) {
  server_.status().idle("waiting for a TrainPolicy goal");
}

ftncfm_msgs::TrainPolicyResult TrainNode::run(const ftncfm_msgs::TrainPolicyGoal& goal,
                                              const ProgressSink& progress,
                                              const CancelToken& cancel) {
  const TrainingJobSpec spec = trainingJobSpec(goal, params_.defaults);
  const std::string run_name = goal.run_name.empty()
                                   ? std::filesystem::path(goal.checkpoint_path).stem().string()
                                   : goal.run_name;
  ROS_INFO_STREAM("train_node: run '"
                  << run_name << "' on " << spec.dataset_path << " -> " << spec.checkpoint_path
                  << " (state " << spec.options.config.checkpoint_path
                  << (goal.resume_from.empty() ? "" : ", resuming from ") << goal.resume_from
                  << ")");
  double last_validation = std::numeric_limits<double>::quiet_NaN();
  const auto report = [&](const TrainingProgress& p) {
    if (!std::isnan(p.val_loss)) last_validation = p.val_loss;
    ftncfm_msgs::TrainingProgress msg;
    msg.header.stamp = ros::Time::now();
    msg.run_name = run_name;
    msg.step = static_cast<uint32_t>(p.step);
    msg.total_steps = static_cast<uint32_t>(p.total_steps);
    msg.train_loss = static_cast<float>(p.train_loss);
    msg.validation_loss = static_cast<float>(last_validation);
    msg.learning_rate = static_cast<float>(p.learning_rate);
    msg.samples_per_second = static_cast<float>(p.samples_per_second);
    progress_pub_.publish(msg);
    ROS_INFO("train_node[%s]: step %lld/%lld  loss %.5f  val %.5f  lr %.2g  %.0f samples/s  %.1f s",
             run_name.c_str(), static_cast<long long>(p.step),
             static_cast<long long>(p.total_steps), p.train_loss, last_validation, p.learning_rate,
             p.samples_per_second, p.elapsed_seconds);
    Progress feedback;
    feedback.stage = "training";
    feedback.done = static_cast<uint64_t>(p.step);
    feedback.total = static_cast<uint64_t>(p.total_steps);
    feedback.loss = p.train_loss;
    if (p.step > 0) {
      feedback.eta_seconds = p.elapsed_seconds / static_cast<double>(p.step) *
                             static_cast<double>(p.total_steps - p.step);
    }
    progress(feedback);
  };
  const TrainingJobResult job = [&] {
    try {
      return runTrainingJob(spec, report, &cancel);
    } catch (const Cancelled&) {
      ROS_WARN_STREAM("train_node: run '" << run_name << "' cancelled; resume with resume_from: "
                                          << spec.options.config.checkpoint_path);
      throw;
    }
  }();
  ROS_INFO_STREAM("train_node: run '" << run_name << "' " << job.training.steps << " steps in "
                                      << job.training.seconds << " s (" << job.training.stop_reason
                                      << "), final val " << job.training.final_val_loss << " -> "
                                      << spec.checkpoint_path);
  ftncfm_msgs::TrainPolicyResult result;
  result.checkpoint_path = spec.checkpoint_path;
  result.state_path = spec.options.config.checkpoint_path;
  result.dataset_id = job.dataset_id;
  result.train_samples = static_cast<uint32_t>(job.train_samples);
  result.steps = static_cast<uint64_t>(job.training.steps);
  result.seconds = job.training.seconds;
  result.stop_reason = job.training.stop_reason;
  result.best_validation_loss = job.training.best_val_loss;
  result.final_validation_loss = job.training.final_val_loss;
  return result;
}

}  // namespace ftncfm::models
