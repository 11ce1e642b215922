// distill_node's side of distributed stage 3 (distill_workers: true): the tasks of an
// independent-tasks goal go to distill_worker nodes, possibly on other machines under the same
// master, over the protocol stage 1 uses: workers ask for a task (~request_task), download the
// data set and the guide by checksum (~fetch_blob), send heartbeats (~heartbeats) and deliver the
// task's synthetic tensors (~submit_task). A task whose worker goes silent for heartbeat_timeout
// is given to the next worker that asks; the first result of a task wins. The coreset does not
// depend on which worker ran which task. docs/distill.md, "Distill workers".
#pragma once

#include <ftncfm_msgs/RequestDistillTask.h>
#include <ftncfm_msgs/SubmitDistillTask.h>
#include <ftncfm_msgs/WorkerHeartbeat.h>
#include <ros/ros.h>

#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "ftncfm_core/progress.h"
#include "ftncfm_core/shard_scheduler.h"
#include "ftncfm_distill/task_distillation.h"
#include "ftncfm_ros/blob_transfer.h"

namespace ftncfm {
namespace distill {

struct DistillTaskCoordinatorParams {
  double heartbeat_timeout = 10.0;  // s without a heartbeat before a worker's task is reassigned
  double no_worker_timeout = 60.0;  // s without any live worker while tasks are open -> abort
  double retry_after = 0.5;         // s a worker waits when no task is free
  uint32_t max_blob_piece_bytes = 8u << 20;  // upper bound of one FetchBlob answer

  // Reads the private parameters of nh; throws std::invalid_argument naming a bad one.
  static DistillTaskCoordinatorParams loadFromROS(const ros::NodeHandle& nh);
};

class DistillTaskCoordinator {
 public:
  DistillTaskCoordinator(ros::NodeHandle& private_nh, const DistillTaskCoordinatorParams& params);

  // Hands out the assignments, serves the two files, and waits for every task's result (in the
  // assignments' order). progress(iterations done, iterations in all) is called while waiting.
  // Throws Cancelled on cancel and std::runtime_error when no worker is alive for
  // no_worker_timeout.
  std::vector<TaskCoreset> distribute(const std::vector<TaskAssignment>& assignments,
                                      const std::string& dataset_path,
                                      const std::string& guide_path,
                                      const std::function<void(uint64_t, uint64_t)>& progress,
                                      const CancelToken& cancel);

  // Who distilled each task in the last run (empty before), for logs and tests.
  std::vector<std::string> lastWorkers() const;

 private:
  struct Job;
  bool requestTask(ftncfm_msgs::RequestDistillTask::Request& req,
                   ftncfm_msgs::RequestDistillTask::Response& res);
  bool submitTask(ftncfm_msgs::SubmitDistillTask::Request& req,
                  ftncfm_msgs::SubmitDistillTask::Response& res);
  void onHeartbeat(const ftncfm_msgs::WorkerHeartbeat::ConstPtr& msg);

  DistillTaskCoordinatorParams params_;
  mutable std::mutex mutex_;  // guards everything below (action thread and service callbacks)
  std::shared_ptr<Job> job_;  // set only while tasks are out
  uint64_t job_counter_ = 0;
  std::vector<std::string> last_workers_;
  std::map<std::string, ftncfm_msgs::WorkerHeartbeat> last_heartbeat_;

  ftncfm_ros::BlobServer blobs_;
  ros::Subscriber heartbeats_;
  ros::ServiceServer request_task_;
  ros::ServiceServer submit_task_;
};

}  // namespace distill
}  // namespace ftncfm
