#include "ftncfm_distill/distill_worker.h"

#include <ftncfm_msgs/SubmitDistillTask.h>
#include <ftncfm_msgs/WorkerHeartbeat.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "ftncfm_core/checksum.h"
#include "ftncfm_models/policy_model.h"

namespace ftncfm {
namespace distill {

DistillWorkerParams DistillWorkerParams::loadFromROS(const ros::NodeHandle& nh) {
  DistillWorkerParams p;
  p.worker = ftncfm_ros::ShardWorkerParams::loadFromROS(nh, "/distill_node", "ftncfm_distill");
  nh.param<std::string>("device", p.device, p.device);
  nh.param("die_after_iterations", p.die_after_iterations, p.die_after_iterations);
  nh.param("iteration_delay", p.iteration_delay, p.iteration_delay);
  if (p.die_after_iterations < 0) {
    throw std::invalid_argument("parameter die_after_iterations must be >= 0");
  }
  if (p.iteration_delay < 0) throw std::invalid_argument("parameter iteration_delay must be >= 0");
  return p;
}

DistillWorker::DistillWorker(ros::NodeHandle& nh, const DistillWorkerParams& params)
    : params_(params), worker_(nh, params.worker) {
  models::setTorchThreads(params_.worker.threads);
  std::filesystem::create_directories(params_.worker.work_dir);
  ROS_INFO_STREAM("distill_worker " << params_.worker.worker_id << ": coordinator "
                                    << params_.worker.coordinator << ", work_dir "
                                    << params_.worker.work_dir);
}

void DistillWorker::run() {
  worker_.serve<ftncfm_msgs::RequestDistillTask>(
      "request_task", [this](const auto& task) { distillAssignment(task); },
      [](const auto& task) {
        return "task " + std::to_string(task.task_index) + " ('" + task.task + "')";
      });
}

void DistillWorker::distillAssignment(const ftncfm_msgs::RequestDistillTask::Response& task) {
  const std::string& worker_id = params_.worker.worker_id;
  TaskAssignment assignment;
  assignment.task_index = task.task_index;
  assignment.task = task.task;
  assignment.budget = task.budget;
  assignment.probabilities = task.probabilities;
  assignment.params = paramsFromJson(task.params_json);
  assignment.params.device = params_.device;
  // The task's checkpoint is the worker's own (the coordinator's path means nothing here), named
  // by the inputs and the trajectory: a worker restarted and given the same task again resumes.
  assignment.params.checkpoint_path = (std::filesystem::path(params_.worker.work_dir) /
                                       (task.dataset_checksum + "-" + task.guide_checksum + "-" +
                                        hex64(fnv1a64(trajectoryJson(assignment.params))) +
                                        ".task" + std::to_string(task.task_index) + ".ckpt"))
                                          .string();
  const auto iterations = static_cast<uint32_t>(assignment.params.max_iterations);
  worker_.busy(ftncfm_msgs::WorkerHeartbeat::FETCHING, task.job_id, task.task_index, iterations);
  const std::string key = task.dataset_checksum + "/" + task.guide_checksum;
  if (!distiller_ || distiller_key_ != key) {
    distiller_.reset();
    const std::string dataset = worker_.fetch(task.dataset_checksum, task.dataset_bytes);
    const std::string guide = worker_.fetch(task.guide_checksum, task.guide_bytes);
    distiller_ = std::make_unique<TaskDistiller>(dataset, guide, params_.device);
    distiller_key_ = key;
  }
  worker_.busy(ftncfm_msgs::WorkerHeartbeat::DISTILLING, task.job_id, task.task_index, iterations);
  const auto start = std::chrono::steady_clock::now();
  TaskCallbacks callbacks;
  callbacks.iteration = [&](int64_t done, int64_t, double) {
    worker_.progress(static_cast<uint32_t>(done));
    if (params_.die_after_iterations > 0 && done >= params_.die_after_iterations &&
        done < assignment.params.max_iterations) {
      ROS_WARN_STREAM("distill_worker "
                      << worker_id << ": die_after_iterations = " << params_.die_after_iterations
                      << ": exiting in the middle of a task");
      std::_Exit(3);  // a crash: no clean-up, no more heartbeats, no result
    }
    if (params_.iteration_delay > 0) worker_.pause(params_.iteration_delay);
  };
  callbacks.cancelled = [] { return !ros::ok(); };
  const TaskCoreset out = distiller_->distill(assignment, callbacks);

  ftncfm_msgs::SubmitDistillTask submit;
  auto& r = submit.request;
  r.worker_id = worker_id;
  r.job_id = task.job_id;
  r.task_index = task.task_index;
  r.image_shape = out.image_shape;
  r.images = out.images;
  r.state_shape = out.state_shape;
  r.states = out.states;
  r.action_shape = out.action_shape;
  r.actions = out.actions;
  r.init_rows = out.init_rows;
  r.nearest_rows = out.nearest_rows;
  r.nearest_distances = out.nearest_distances;
  r.status = out.status;
  r.iterations = out.iterations;
  r.final_loss = out.final_loss;
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ros::ServiceClient client = worker_.nodeHandle().serviceClient<ftncfm_msgs::SubmitDistillTask>(
      worker_.service("submit_task"));
  if (!client.call(submit)) throw std::runtime_error("SubmitDistillTask call failed");
  if (!submit.response.accepted) {
    ROS_WARN_STREAM("distill_worker " << worker_id << ": task " << task.task_index
                                      << " not accepted: " << submit.response.reason);
  }
}

}  // namespace distill
}  // namespace ftncfm
