#include "ftncfm_distill/distill_task_coordinator.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "ftncfm_ros/master_watch.h"
#include "ftncfm_ros/parameter.h"

namespace ftncfm {
namespace distill {
namespace {

int64_t elementCount(const std::vector<int64_t>& shape) {
  int64_t count = 1;
  for (int64_t size : shape) {
    if (size < 0) return -1;
    count *= size;
  }
  return shape.empty() ? -1 : count;
}

}  // namespace

DistillTaskCoordinatorParams DistillTaskCoordinatorParams::loadFromROS(const ros::NodeHandle& nh) {
  using ftncfm_ros::getPositiveParam;
  DistillTaskCoordinatorParams p;
  p.heartbeat_timeout = getPositiveParam(nh, "heartbeat_timeout", p.heartbeat_timeout);
  p.no_worker_timeout = getPositiveParam(nh, "no_worker_timeout", p.no_worker_timeout);
  p.retry_after = getPositiveParam(nh, "retry_after", p.retry_after);
  p.max_blob_piece_bytes = static_cast<uint32_t>(
      getPositiveParam<int>(nh, "max_blob_piece_bytes", static_cast<int>(p.max_blob_piece_bytes)));
  return p;
}

struct DistillTaskCoordinator::Job {
  Job(const std::vector<TaskAssignment>& a, double timeout)
      : assignments(a), scheduler(a.size(), timeout), results(a.size()) {}
  std::string id;
  std::vector<TaskAssignment> assignments;
  BlobInfo dataset, guide;
  ShardScheduler scheduler;
  std::vector<TaskCoreset> results;
};

DistillTaskCoordinator::DistillTaskCoordinator(ros::NodeHandle& private_nh,
                                               const DistillTaskCoordinatorParams& params)
    : params_(params),
      blobs_(private_nh, "fetch_blob", params.max_blob_piece_bytes),
      heartbeats_(
          private_nh.subscribe("heartbeats", 100, &DistillTaskCoordinator::onHeartbeat, this)),
      request_task_(
          private_nh.advertiseService("request_task", &DistillTaskCoordinator::requestTask, this)),
      submit_task_(
          private_nh.advertiseService("submit_task", &DistillTaskCoordinator::submitTask, this)) {}

std::vector<std::string> DistillTaskCoordinator::lastWorkers() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return last_workers_;
}

std::vector<TaskCoreset> DistillTaskCoordinator::distribute(
    const std::vector<TaskAssignment>& assignments, const std::string& dataset_path,
    const std::string& guide_path, const std::function<void(uint64_t, uint64_t)>& progress,
    const CancelToken& cancel) {
  auto job = std::make_shared<Job>(assignments, params_.heartbeat_timeout);
  job->dataset = describeBlob(dataset_path);
  job->guide = describeBlob(guide_path);
  uint64_t total = 0;
  for (const TaskAssignment& a : assignments)
    total += static_cast<uint64_t>(a.params.max_iterations);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job->id =
        job->dataset.checksum + "-" + job->guide.checksum + "-" + std::to_string(++job_counter_);
    job_ = job;
    last_heartbeat_.clear();
    blobs_.serve({job->dataset, job->guide});
  }
  // Whatever happens below, workers must stop getting (and delivering to) this job.
  struct ClearJob {
    DistillTaskCoordinator* self;
    ~ClearJob() {
      std::lock_guard<std::mutex> lock(self->mutex_);
      self->job_.reset();
    }
  } clear_job{this};
  ROS_INFO_STREAM("distill_node: " << assignments.size() << " tasks for distill workers (job "
                                   << job->id << ")");
  double last_live = monotonicSeconds();
  // A restarted master leaves the workers unable to find request_task: end the job saying so.
  ftncfm_ros::MasterWatch master(request_task_.getService(), params_.no_worker_timeout);
  while (true) {
    cancel.throwIfCancelled();
    uint64_t done = 0;
    const std::string master_lost = master.check(monotonicSeconds());
    if (!master_lost.empty()) throw std::runtime_error(master_lost);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const double now = monotonicSeconds();
      for (uint32_t task : job->scheduler.expire(now)) {
        ROS_WARN_STREAM("distill_node: task " << task << " ('" << job->assignments[task].task
                                              << "') timed out (no heartbeat for "
                                              << params_.heartbeat_timeout
                                              << " s); it will be reassigned");
      }
      if (job->scheduler.done()) break;
      if (job->scheduler.liveWorkers(now) > 0) last_live = now;
      if (now - last_live > params_.no_worker_timeout) {
        throw std::runtime_error(
            "no distill_worker was alive for " + std::to_string(params_.no_worker_timeout) +
            " s (no_worker_timeout) with " +
            std::to_string(job->scheduler.shardCount() - job->scheduler.completedCount()) +
            " tasks open: start distill_worker nodes (launch/distill_workers.launch)");
      }
      for (size_t k = 0; k < job->results.size(); ++k) {
        if (job->scheduler.isComplete(static_cast<uint32_t>(k))) {
          done += static_cast<uint64_t>(job->assignments[k].params.max_iterations);
        }
      }
      for (const auto& [worker, beat] : last_heartbeat_) {
        if (beat.job_id != job->id || beat.state != ftncfm_msgs::WorkerHeartbeat::DISTILLING) {
          continue;
        }
        if (beat.shard_id < job->results.size() && !job->scheduler.isComplete(beat.shard_id)) {
          done += beat.chunks_done;
        }
      }
    }
    if (progress) progress(std::min(done, total), total);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  std::lock_guard<std::mutex> lock(mutex_);
  last_workers_.clear();
  for (size_t k = 0; k < job->results.size(); ++k) {
    last_workers_.push_back(job->scheduler.scoredBy(static_cast<uint32_t>(k)));
  }
  if (progress) progress(total, total);
  return job->results;
}

bool DistillTaskCoordinator::requestTask(ftncfm_msgs::RequestDistillTask::Request& req,
                                         ftncfm_msgs::RequestDistillTask::Response& res) {
  res.assigned = false;
  res.retry_after = params_.retry_after;
  if (req.worker_id.empty()) return true;
  std::lock_guard<std::mutex> lock(mutex_);
  if (!job_) return true;
  const auto task = job_->scheduler.assign(req.worker_id, monotonicSeconds());
  if (!task) return true;
  const TaskAssignment& a = job_->assignments[*task];
  res.assigned = true;
  res.job_id = job_->id;
  res.task_index = a.task_index;
  res.task = a.task;
  res.budget = a.budget;
  res.probabilities = a.probabilities;
  res.params_json = paramsJson(a.params);
  res.dataset_checksum = job_->dataset.checksum;
  res.dataset_bytes = job_->dataset.bytes;
  res.guide_checksum = job_->guide.checksum;
  res.guide_bytes = job_->guide.bytes;
  ROS_INFO_STREAM("distill_node: task " << *task << " ('" << a.task << "', " << a.budget
                                        << " samples) -> " << req.worker_id);
  return true;
}

bool DistillTaskCoordinator::submitTask(ftncfm_msgs::SubmitDistillTask::Request& req,
                                        ftncfm_msgs::SubmitDistillTask::Response& res) {
  std::lock_guard<std::mutex> lock(mutex_);
  res.accepted = false;
  if (!job_ || req.job_id != job_->id) {
    res.reason = "no such job (finished or cancelled)";
  } else if (req.task_index >= job_->results.size()) {
    res.reason = "no task " + std::to_string(req.task_index);
  } else if (job_->scheduler.isComplete(req.task_index)) {
    res.reason = "duplicate: task already distilled";
  } else {
    const TaskAssignment& a = job_->assignments[req.task_index];
    const int64_t m = a.budget;
    const bool sizes_ok =
        !req.image_shape.empty() && req.image_shape[0] == m &&
        elementCount(req.image_shape) == static_cast<int64_t>(req.images.size()) &&
        !req.state_shape.empty() && req.state_shape[0] == m &&
        elementCount(req.state_shape) == static_cast<int64_t>(req.states.size()) &&
        !req.action_shape.empty() && req.action_shape[0] == m &&
        elementCount(req.action_shape) == static_cast<int64_t>(req.actions.size()) &&
        static_cast<int64_t>(req.nearest_rows.size()) == m &&
        req.nearest_distances.size() == req.nearest_rows.size();
    if (!sizes_ok) {
      res.reason = "wrong sizes for a task of " + std::to_string(m) + " samples";
    } else {
      TaskCoreset& out = job_->results[req.task_index];
      out.task_index = req.task_index;
      out.task = a.task;
      out.image_shape = req.image_shape;
      out.state_shape = req.state_shape;
      out.action_shape = req.action_shape;
      out.images = req.images;
      out.states = req.states;
      out.actions = req.actions;
      out.init_rows = req.init_rows;
      out.nearest_rows = req.nearest_rows;
      out.nearest_distances = req.nearest_distances;
      out.status = req.status;
      out.iterations = req.iterations;
      out.final_loss = req.final_loss;
      res.accepted = job_->scheduler.complete(req.task_index, req.worker_id);
      if (res.accepted) {
        ROS_INFO_STREAM("distill_node: task "
                        << req.task_index << " ('" << a.task << "') from " << req.worker_id << ": "
                        << req.iterations << " iterations (" << req.status << ") in " << req.seconds
                        << " s");
      }
    }
  }
  if (!res.accepted) {
    ROS_WARN_STREAM("distill_node: result of task " << req.task_index << " from " << req.worker_id
                                                    << " dropped: " << res.reason);
  }
  return true;
}

void DistillTaskCoordinator::onHeartbeat(const ftncfm_msgs::WorkerHeartbeat::ConstPtr& msg) {
  std::lock_guard<std::mutex> lock(mutex_);
  last_heartbeat_[msg->worker_id] = *msg;
  if (job_) job_->scheduler.heartbeat(msg->worker_id, monotonicSeconds());
}

}  // namespace distill
}  // namespace ftncfm
