// A distill worker: asks distill_node for a task (~request_task), downloads the data set and the
// guide by checksum into its own work_dir (once per pair; no shared file system needed),
// distills the task with its own psi and seed (task_distillation.h) and delivers the synthetic
// tensors (~submit_task); heartbeats count its iterations meanwhile. A task's checkpoint lives in
// work_dir, so a restarted worker that gets the same task again resumes it. Parameters:
// config/distill_worker.yaml; protocol: docs/distill.md, "Distill workers".
#pragma once

#include <ftncfm_msgs/RequestDistillTask.h>
#include <ros/ros.h>

#include <memory>
#include <string>

#include "ftncfm_distill/task_distillation.h"
#include "ftncfm_ros/shard_worker.h"

namespace ftncfm {
namespace distill {

struct DistillWorkerParams {
  ftncfm_ros::ShardWorkerParams worker;  // id, coordinator (/distill_node), work_dir, threads, ...
  std::string device = "cpu";            // where the task's tensors live
  // Fault injection for tests and demos (0 = off): exit abruptly after this many iterations of a
  // task (a crash mid-task), and sleep this long after every iteration (a slow machine).
  int die_after_iterations = 0;
  double iteration_delay = 0.0;

  // Reads the private parameters of nh; throws std::invalid_argument on bad values.
  static DistillWorkerParams loadFromROS(const ros::NodeHandle& nh);
};

class DistillWorker {
 public:
  DistillWorker(ros::NodeHandle& nh, const DistillWorkerParams& params);
  // Serves tasks until ROS shuts down; callbacks (the heartbeat timer) need a running spinner.
  void run();

 private:
  void distillAssignment(const ftncfm_msgs::RequestDistillTask::Response& task);

  DistillWorkerParams params_;
  ftncfm_ros::ShardWorker worker_;
  std::unique_ptr<TaskDistiller> distiller_;
  std::string distiller_key_;  // dataset + guide checksums of distiller_
};

}  // namespace distill
}  // namespace ftncfm
