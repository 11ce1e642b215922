#include "ftncfm_ros/shard_worker.h"

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include <ftncfm_msgs/PipelineStatus.h>

#include "ftncfm_ros/blob_transfer.h"

namespace ftncfm_ros {
namespace {

std::string defaultWorkDir(const std::string& package, const std::string& worker_id) {
  const char* ros_home = std::getenv("ROS_HOME");
  const char* home = std::getenv("HOME");
  const std::filesystem::path base = ros_home
                                         ? std::filesystem::path(ros_home)
                                         : std::filesystem::path(home ? home : "/tmp") / ".ros";
  return (base / package / worker_id).string();
}

}  // namespace

ShardWorkerParams ShardWorkerParams::loadFromROS(const ros::NodeHandle& nh,
                                                 const std::string& default_coordinator,
                                                 const std::string& package) {
  ShardWorkerParams p;
  std::string name = ros::this_node::getName();
  if (!name.empty() && name.front() == '/') name.erase(0, 1);
  nh.param<std::string>("worker_id", p.worker_id, "");
  if (p.worker_id.empty()) p.worker_id = name;
  nh.param<std::string>("coordinator", p.coordinator, default_coordinator);
  nh.param<std::string>("work_dir", p.work_dir, "");
  if (p.work_dir.empty()) p.work_dir = defaultWorkDir(package, p.worker_id);
  nh.param("threads", p.threads, p.threads);
  nh.param("heartbeat_rate", p.heartbeat_rate, p.heartbeat_rate);
  nh.param("poll_period", p.poll_period, p.poll_period);
  int piece = static_cast<int>(p.blob_piece_bytes);
  nh.param("blob_piece_bytes", piece, piece);
  if (p.threads <= 0) throw std::invalid_argument("parameter threads must be positive");
  if (!(p.heartbeat_rate > 0)) throw std::invalid_argument("parameter heartbeat_rate must be > 0");
  if (!(p.poll_period > 0)) throw std::invalid_argument("parameter poll_period must be > 0");
  if (piece <= 0) throw std::invalid_argument("parameter blob_piece_bytes must be positive");
  p.blob_piece_bytes = static_cast<uint32_t>(piece);
  return p;
}

ShardWorker::ShardWorker(ros::NodeHandle& nh, const ShardWorkerParams& params)
    : params_(params),
      nh_(nh),
      cache_(params.work_dir),
      diagnostics_(params.worker_id + ": work of " + params.coordinator),
      heartbeat_pub_(
          nh_.advertise<ftncfm_msgs::WorkerHeartbeat>(params.coordinator + "/heartbeats", 10)),
      heartbeat_timer_(nh_.createTimer(ros::Duration(1.0 / params.heartbeat_rate),
                                       &ShardWorker::heartbeat, this)),
      master_watch_(nh_, IdleMasterWatch::WorkerOf{params.coordinator}) {
  beat_.worker_id = params_.worker_id;
  beat_.state = ftncfm_msgs::WorkerHeartbeat::IDLE;
}

void ShardWorker::busy(uint8_t state, const std::string& job_id, uint32_t shard_id,
                       uint32_t total) {
  std::lock_guard<std::mutex> lock(mutex_);
  beat_.state = state;
  beat_.job_id = job_id;
  beat_.shard_id = shard_id;
  beat_.chunks_done = 0;
  beat_.chunks_total = total;
}

void ShardWorker::progress(uint32_t done) {
  std::lock_guard<std::mutex> lock(mutex_);
  beat_.chunks_done = done;
}

void ShardWorker::idle() {
  std::lock_guard<std::mutex> lock(mutex_);
  beat_.state = ftncfm_msgs::WorkerHeartbeat::IDLE;
  beat_.job_id.clear();
  beat_.chunks_done = beat_.chunks_total = 0;
}

void ShardWorker::failed(const std::string& error) {
  ROS_ERROR_STREAM(ros::this_node::getName() << " " << params_.worker_id << ": " << error);
  ftncfm::Progress progress;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    progress.stage = beat_.job_id;
  }
  diagnostics_.update(ftncfm_msgs::PipelineStatus::FAILED, progress, error);
}

std::string ShardWorker::fetch(const std::string& checksum, uint64_t bytes) {
  return fetchBlob(nh_, service("fetch_blob"), cache_, checksum, bytes, params_.blob_piece_bytes);
}

void ShardWorker::pause(double seconds) {
  std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
}

void ShardWorker::heartbeat(const ros::TimerEvent&) {
  ftncfm_msgs::WorkerHeartbeat msg;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    msg = beat_;
  }
  msg.header.stamp = ros::Time::now();
  heartbeat_pub_.publish(msg);
  ftncfm::Progress progress;  // the heartbeat as diagnostics: stage = what and which shard
  if (msg.state != ftncfm_msgs::WorkerHeartbeat::IDLE) {
    const char* what = msg.state == ftncfm_msgs::WorkerHeartbeat::FETCHING  ? "fetching"
                       : msg.state == ftncfm_msgs::WorkerHeartbeat::SCORING ? "scoring"
                                                                            : "distilling";
    progress.stage =
        std::string(what) + " " + msg.job_id + " shard " + std::to_string(msg.shard_id);
    progress.done = msg.chunks_done;
    progress.total = msg.chunks_total;
  }
  diagnostics_.update(msg.state == ftncfm_msgs::WorkerHeartbeat::IDLE
                          ? ftncfm_msgs::PipelineStatus::IDLE
                          : ftncfm_msgs::PipelineStatus::RUNNING,
                      progress, "");
}

}  // namespace ftncfm_ros
