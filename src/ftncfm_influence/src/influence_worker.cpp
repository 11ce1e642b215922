#include "ftncfm_influence/influence_worker.h"

#include <ftncfm_msgs/FetchBlob.h>
#include <ftncfm_msgs/SubmitShard.h>
#include <ftncfm_msgs/WorkerHeartbeat.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <thread>

#include "ftncfm_models/policy_model.h"

namespace ftncfm::influence {

using models::setTorchThreads;
namespace {

std::string defaultWorkDir(const std::string& worker_id) {
  const char* ros_home = std::getenv("ROS_HOME");
  const char* home = std::getenv("HOME");
  const std::filesystem::path base = ros_home
                                         ? std::filesystem::path(ros_home)
                                         : std::filesystem::path(home ? home : "/tmp") / ".ros";
  return (base / "ftncfm_influence" / worker_id).string();
}

}  // namespace

InfluenceWorkerParams InfluenceWorkerParams::loadFromROS(const ros::NodeHandle& nh) {
  InfluenceWorkerParams p;
  std::string name = ros::this_node::getName();
  if (!name.empty() && name.front() == '/') name.erase(0, 1);
  nh.param<std::string>("worker_id", p.worker_id, "");
  if (p.worker_id.empty()) p.worker_id = name;
  nh.param<std::string>("coordinator", p.coordinator, p.coordinator);
  nh.param<std::string>("work_dir", p.work_dir, "");
  if (p.work_dir.empty()) p.work_dir = defaultWorkDir(p.worker_id);
  nh.param("threads", p.threads, p.threads);
  nh.param("heartbeat_rate", p.heartbeat_rate, p.heartbeat_rate);
  nh.param("poll_period", p.poll_period, p.poll_period);
  int piece = static_cast<int>(p.blob_piece_bytes);
  nh.param("blob_piece_bytes", piece, piece);
  nh.param("die_after_chunks", p.die_after_chunks, p.die_after_chunks);
  nh.param("chunk_delay", p.chunk_delay, p.chunk_delay);
  if (p.threads <= 0) throw std::invalid_argument("parameter threads must be positive");
  if (!(p.heartbeat_rate > 0)) throw std::invalid_argument("parameter heartbeat_rate must be > 0");
  if (!(p.poll_period > 0)) throw std::invalid_argument("parameter poll_period must be > 0");
  if (piece <= 0) throw std::invalid_argument("parameter blob_piece_bytes must be positive");
  if (p.die_after_chunks < 0)
    throw std::invalid_argument("parameter die_after_chunks must be >= 0");
  if (p.chunk_delay < 0) throw std::invalid_argument("parameter chunk_delay must be >= 0");
  p.blob_piece_bytes = static_cast<uint32_t>(piece);
  return p;
}

InfluenceWorker::InfluenceWorker(ros::NodeHandle& nh, const InfluenceWorkerParams& params)
    : params_(params),
      nh_(nh),
      cache_(params.work_dir),
      heartbeat_pub_(
          nh_.advertise<ftncfm_msgs::WorkerHeartbeat>(params.coordinator + "/heartbeats", 10)),
      heartbeat_timer_(nh_.createTimer(ros::Duration(1.0 / params.heartbeat_rate),
                                       &InfluenceWorker::heartbeat, this)) {
  setTorchThreads(params_.threads);
  ROS_INFO_STREAM("influence_worker " << params_.worker_id << ": coordinator "
                                      << params_.coordinator << ", work_dir " << params_.work_dir);
}

void InfluenceWorker::heartbeat(const ros::TimerEvent&) {
  ftncfm_msgs::WorkerHeartbeat msg;
  msg.header.stamp = ros::Time::now();
  msg.worker_id = params_.worker_id;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    msg.state = state_;
    msg.job_id = job_id_;
    msg.shard_id = shard_id_;
    msg.chunks_done = chunks_done_;
    msg.chunks_total = chunks_total_;
  }
  heartbeat_pub_.publish(msg);
}

void InfluenceWorker::run() {
  ros::ServiceClient request =
      nh_.serviceClient<ftncfm_msgs::RequestShard>(params_.coordinator + "/request_shard");
  const auto pause = [](double seconds) {
    std::this_thread::sleep_for(std::chrono::duration<double>(seconds));
  };
  while (ros::ok()) {
    if (!request.waitForExistence(ros::Duration(params_.poll_period))) continue;
    ftncfm_msgs::RequestShard srv;
    srv.request.worker_id = params_.worker_id;
    if (!request.call(srv)) {
      pause(params_.poll_period);
      continue;
    }
    if (!srv.response.assigned) {
      pause(srv.response.retry_after > 0 ? srv.response.retry_after : params_.poll_period);
      continue;
    }
    try {
      scoreAssignment(srv.response);
    } catch (const std::exception& err) {
      ROS_ERROR_STREAM("influence_worker " << params_.worker_id << ": shard "
                                           << srv.response.shard_id << " failed: " << err.what());
      pause(params_.poll_period);
    }
    std::lock_guard<std::mutex> lock(state_mutex_);
    state_ = ftncfm_msgs::WorkerHeartbeat::IDLE;
    job_id_.clear();
    chunks_done_ = chunks_total_ = 0;
  }
}

std::string InfluenceWorker::fetch(const std::string& checksum, uint64_t bytes) {
  ros::ServiceClient client =
      nh_.serviceClient<ftncfm_msgs::FetchBlob>(params_.coordinator + "/fetch_blob");
  return cache_.ensure(checksum, bytes, [&](uint64_t offset, uint64_t* total) {
    ftncfm_msgs::FetchBlob srv;
    srv.request.checksum = checksum;
    srv.request.offset = offset;
    srv.request.max_bytes = params_.blob_piece_bytes;
    if (!client.call(srv)) throw std::runtime_error("FetchBlob call failed for " + checksum);
    if (!srv.response.found) throw std::runtime_error("FetchBlob: " + srv.response.error);
    *total = srv.response.total_bytes;
    return srv.response.data;
  });
}

void InfluenceWorker::scoreAssignment(const ftncfm_msgs::RequestShard::Response& shard) {
  const uint32_t chunk = shard.chunk_size > 0 ? shard.chunk_size : 1;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    state_ = ftncfm_msgs::WorkerHeartbeat::FETCHING;
    job_id_ = shard.job_id;
    shard_id_ = shard.shard_id;
    chunks_done_ = 0;
    chunks_total_ = static_cast<uint32_t>((shard.sample_indices.size() + chunk - 1) / chunk);
  }
  const std::string key = shard.dataset_checksum + "/" + shard.model_checksum;
  if (!engine_ || engine_key_ != key) {
    engine_.reset();
    const std::string dataset = fetch(shard.dataset_checksum, shard.dataset_bytes);
    const std::string model = fetch(shard.model_checksum, shard.model_bytes);
    engine_ = std::make_unique<InfluenceEngine>(dataset, model);
    engine_key_ = key;
  }
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    state_ = ftncfm_msgs::WorkerHeartbeat::SCORING;
  }
  const auto start = std::chrono::steady_clock::now();
  ftncfm_msgs::SubmitShard submit;
  submit.request.result.scores =
      engine_->score(shard.sample_indices, shard.s_val, chunk, [this](size_t done, size_t total) {
        {
          std::lock_guard<std::mutex> lock(state_mutex_);
          chunks_done_ = static_cast<uint32_t>(done);
        }
        if (params_.die_after_chunks > 0 && done >= static_cast<size_t>(params_.die_after_chunks) &&
            done < total) {
          ROS_WARN_STREAM("influence_worker " << params_.worker_id
                                              << ": die_after_chunks = " << params_.die_after_chunks
                                              << ": exiting in the middle of a shard");
          std::_Exit(3);  // a crash: no clean-up, no more heartbeats, no result
        }
        if (params_.chunk_delay > 0) {
          std::this_thread::sleep_for(std::chrono::duration<double>(params_.chunk_delay));
        }
        if (!ros::ok()) throw std::runtime_error("shutting down");
      });
  submit.request.result.worker_id = params_.worker_id;
  submit.request.result.job_id = shard.job_id;
  submit.request.result.shard_id = shard.shard_id;
  submit.request.result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ros::ServiceClient client =
      nh_.serviceClient<ftncfm_msgs::SubmitShard>(params_.coordinator + "/submit_shard");
  if (!client.call(submit)) throw std::runtime_error("SubmitShard call failed");
  if (!submit.response.accepted) {
    ROS_WARN_STREAM("influence_worker " << params_.worker_id << ": shard " << shard.shard_id
                                        << " not accepted: " << submit.response.reason);
  }
}

}  // namespace ftncfm::influence
