#include "ftncfm_distill/distill_node.h"

#include <ftncfm_msgs/DistillProgress.h>

#include <chrono>
#include <filesystem>
#include <stdexcept>

#include "ftncfm_distill/coreset_options.h"
#include "ftncfm_influence/influence_results.h"
#include "ftncfm_influence/record_conversions.h"
#include "ftncfm_ros/parameter.h"

namespace ftncfm {
namespace distill {

DistillNodeParams DistillNodeParams::loadFromROS(const ros::NodeHandle& nh) {
  DistillNodeParams p;
  ftncfm_ros::loadTextParameters(
      nh, coresetOptionNames(),
      [&p](const std::string& name, const std::vector<std::string>& values) {
        if (values.size() != 1) throw std::invalid_argument("expected one value");
        setCoresetOption(p.defaults, name, values.front());
      });
  p.defaults.guide_path = ftncfm_ros::getParam<std::string>(nh, "guide_path", "");
  p.weights_topic_timeout =
      ftncfm_ros::getPositiveParam(nh, "weights_topic_timeout", p.weights_topic_timeout);
  p.distill_workers = ftncfm_ros::getParam(nh, "distill_workers", p.distill_workers);
  p.coordinator = DistillTaskCoordinatorParams::loadFromROS(nh);
  if (p.distill_workers && !p.defaults.params.independent_tasks) {
    throw std::invalid_argument("parameter " + nh.resolveName("distill_workers") +
                                " needs independent_tasks: true (each task with its own psi)");
  }
  // Reject bad defaults at start-up, not at the first goal (paths are the goal's).
  CoresetJobSpec check = p.defaults;
  check.params.checkpoint_path.clear();
  if (check.threads <= 0) throw std::invalid_argument("parameter threads must be positive");
  validate(check.params);
  return p;
}

CoresetJobSpec distillJobSpec(const ftncfm_msgs::DistillGoal& goal,
                              const CoresetJobSpec& defaults) {
  CoresetJobSpec spec = defaults;
  spec.dataset_path = goal.dataset_path;
  if (!goal.guide_path.empty()) spec.guide_path = goal.guide_path;
  if (!goal.method.empty()) spec.method = goal.method;
  if (!goal.weight_field.empty()) spec.weight_field = goal.weight_field;
  spec.params.ratio = goal.data_ratio;  // required: 0 is refused like any ratio outside (0, 1]
  if (goal.iterations > 0) spec.params.max_iterations = goal.iterations;
  if (!goal.use_node_seed) spec.params.seed = goal.seed;
  if (goal.output_dir.empty()) throw std::invalid_argument("goal output_dir is empty");
  spec.out_dir = goal.output_dir;
  spec.params.checkpoint_path =
      goal.checkpoint_path.empty()
          ? (std::filesystem::path(goal.output_dir) / "distill.ckpt").string()
          : goal.checkpoint_path;
  if (goal.use_weights_topic && !goal.weights_path.empty()) {
    throw std::invalid_argument("goal names a weights file and use_weights_topic; give one");
  }
  spec.weights_path = goal.use_weights_topic
                          ? (std::filesystem::path(goal.output_dir) / kTopicWeightsFile).string()
                          : goal.weights_path;
  validate(spec, goal.use_weights_topic);  // the topic's copy is written once the goal runs
  return spec;
}

DistillNode::DistillNode(ros::NodeHandle& private_nh, DistillNodeParams params)
    : params_(std::move(params)),
      progress_pub_(private_nh.advertise<ftncfm_msgs::DistillProgress>("distill_progress", 100)),
      records_(private_nh, "influence_records"),
      server_(private_nh, "distill",
              [this](const auto& goal, const auto& progress, const auto& cancel) {
                return run(goal, progress, cancel);
              }) {
  if (params_.distill_workers) {
    coordinator_ = std::make_unique<DistillTaskCoordinator>(private_nh, params_.coordinator);
  }
  server_.status().idle(params_.distill_workers
                            ? "waiting for a Distill goal (tasks go to distill workers)"
                            : "waiting for a Distill goal");
}

void DistillNode::writeTopicWeights(const std::string& path, const CancelToken& cancel) {
  ftncfm_msgs::InfluenceRecordArray::ConstPtr records;
  try {
    records = records_.wait(params_.weights_topic_timeout, cancel);
  } catch (const Cancelled&) {
    throw;
  } catch (const std::runtime_error& err) {
    throw std::runtime_error(std::string("use_weights_topic: ") + err.what() +
                             " (expected an InfluenceRecordArray)");
  }
  ROS_INFO_STREAM("distill_node: " << records->records.size() << " influence records of data set "
                                   << records->dataset_id << " from " << records_.topic());
  influence::writeInfluenceResults(influence::resultsFromRos(*records), path);
}

ftncfm_msgs::DistillResult DistillNode::run(const ftncfm_msgs::DistillGoal& goal,
                                            const ProgressSink& progress,
                                            const CancelToken& cancel) {
  CoresetJobSpec spec = distillJobSpec(goal, params_.defaults);
  const std::string run_name = goal.run_name.empty()
                                   ? std::filesystem::path(spec.out_dir).filename().string()
                                   : goal.run_name;
  if (goal.use_weights_topic) {
    std::filesystem::create_directories(spec.out_dir);
    writeTopicWeights(spec.weights_path, cancel);
    validate(spec);
  }
  ROS_INFO_STREAM("distill_node: run '" << run_name << "': " << spec.method << " at ratio "
                                        << spec.params.ratio << " of " << spec.dataset_path
                                        << " -> " << spec.out_dir);
  CoresetJobCallbacks callbacks;
  std::string stage;
  callbacks.stage = [&](const std::string& name) {
    stage = name;
    ROS_INFO_STREAM("distill_node[" << run_name << "]: " << name);
    Progress p;
    p.stage = name;
    // Independent tasks: the total (the cap times the tasks) comes with the first iteration.
    if (name == "distill" && !spec.params.independent_tasks) {
      p.total = static_cast<uint64_t>(spec.params.max_iterations);
    }
    progress(p);
  };
  callbacks.iteration = [&](const CoresetIteration& it) {
    ftncfm_msgs::DistillProgress msg;
    msg.header.stamp = ros::Time::now();
    msg.run_name = run_name;
    msg.iteration = static_cast<uint32_t>(it.iteration);
    msg.max_iterations = static_cast<uint32_t>(it.max_iterations);
    msg.loss = it.loss;
    msg.frequency_norm_mean = it.frequency_norm_mean;
    msg.frequency_norm_std = it.frequency_norm_std;
    msg.synthetic_lr = it.synthetic_lr;
    msg.psi_lr = it.psi_lr;
    msg.eta_seconds = it.eta_seconds;
    progress_pub_.publish(msg);
    Progress p;
    p.stage = stage;
    p.done = static_cast<uint64_t>(it.iteration);
    p.total = static_cast<uint64_t>(it.max_iterations);
    p.loss = it.loss;
    p.eta_seconds = it.eta_seconds;
    progress(p);
  };
  callbacks.cancelled = [&cancel] { return cancel.cancelled(); };
  if (coordinator_) {
    callbacks.distribute_tasks = [&](const std::vector<TaskAssignment>& assignments) {
      return coordinator_->distribute(
          assignments, spec.dataset_path, spec.guide_path,
          [&](uint64_t done, uint64_t total) {
            Progress p;
            p.stage = "distill";
            p.done = done;
            p.total = total;
            progress(p);
          },
          cancel);
    };
  }
  CoresetJobResult job;
  try {
    job = runCoresetJob(spec, callbacks);
  } catch (const std::exception&) {
    if (cancel.cancelled()) {
      ROS_WARN_STREAM("distill_node: run '" << run_name << "' cancelled; no coreset written, "
                                            << "a goal with the same output_dir resumes from "
                                            << spec.params.checkpoint_path);
      throw Cancelled();
    }
    throw;
  }
  ROS_INFO_STREAM("distill_node: run '" << run_name << "' " << job.samples << " samples ("
                                        << job.status << ") -> " << job.bag_path);
  ftncfm_msgs::DistillResult result;
  result.output_bag = job.bag_path;
  result.manifest_path = job.manifest_path;
  result.weights_path = spec.weights_path;
  result.synthetic_samples = static_cast<uint32_t>(job.samples);
  for (int64_t b : job.budgets) result.budgets.push_back(static_cast<uint32_t>(b));
  result.status = job.status;
  result.iterations = static_cast<uint32_t>(job.iterations);
  result.final_loss = job.final_loss;
  return result;
}

}  // namespace distill
}  // namespace ftncfm
