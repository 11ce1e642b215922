#include "ftncfm_influence/influence_worker.h"

#include <ftncfm_msgs/SubmitShard.h>
#include <ftncfm_msgs/WorkerHeartbeat.h>

#include <chrono>
#include <cstdlib>
#include <stdexcept>

#include "ftncfm_models/policy_model.h"

namespace ftncfm::influence {

using models::setTorchThreads;

InfluenceWorkerParams InfluenceWorkerParams::loadFromROS(const ros::NodeHandle& nh) {
  InfluenceWorkerParams p;
  p.worker =
      ftncfm_ros::ShardWorkerParams::loadFromROS(nh, "/influence_coordinator", "ftncfm_influence");
  nh.param("die_after_chunks", p.die_after_chunks, p.die_after_chunks);
  nh.param("chunk_delay", p.chunk_delay, p.chunk_delay);
  if (p.die_after_chunks < 0)
    throw std::invalid_argument("parameter die_after_chunks must be >= 0");
  if (p.chunk_delay < 0) throw std::invalid_argument("parameter chunk_delay must be >= 0");
  return p;
}

InfluenceWorker::InfluenceWorker(ros::NodeHandle& nh, const InfluenceWorkerParams& params)
    : params_(params), worker_(nh, params.worker) {
  setTorchThreads(params_.worker.threads);
  ROS_INFO_STREAM("influence_worker " << params_.worker.worker_id << ": coordinator "
                                      << params_.worker.coordinator << ", work_dir "
                                      << params_.worker.work_dir);
}

void InfluenceWorker::run() {
  worker_.serve<ftncfm_msgs::RequestShard>(
      "request_shard", [this](const auto& shard) { scoreAssignment(shard); },
      [](const auto& shard) { return "shard " + std::to_string(shard.shard_id); });
}

void InfluenceWorker::scoreAssignment(const ftncfm_msgs::RequestShard::Response& shard) {
  const uint32_t chunk = shard.chunk_size > 0 ? shard.chunk_size : 1;
  const std::string& worker_id = params_.worker.worker_id;
  worker_.busy(ftncfm_msgs::WorkerHeartbeat::FETCHING, shard.job_id, shard.shard_id,
               static_cast<uint32_t>((shard.sample_indices.size() + chunk - 1) / chunk));
  const std::string key = shard.dataset_checksum + "/" + shard.model_checksum;
  if (!engine_ || engine_key_ != key) {
    engine_.reset();
    const std::string dataset = worker_.fetch(shard.dataset_checksum, shard.dataset_bytes);
    const std::string model = worker_.fetch(shard.model_checksum, shard.model_bytes);
    engine_ = std::make_unique<InfluenceEngine>(dataset, model);
    engine_key_ = key;
  }
  worker_.busy(ftncfm_msgs::WorkerHeartbeat::SCORING, shard.job_id, shard.shard_id,
               static_cast<uint32_t>((shard.sample_indices.size() + chunk - 1) / chunk));
  const auto start = std::chrono::steady_clock::now();
  ScoringOptions scoring;
  scoring.chunk_size = chunk;
  // An empty method is a coordinator from before the field: it scored exactly.
  scoring.method = shard.scoring_method.empty() ? ScoringMethod::kExact
                                                : scoringMethodFromName(shard.scoring_method);
  if (shard.relative_step > 0) scoring.relative_step = shard.relative_step;
  ftncfm_msgs::SubmitShard submit;
  submit.request.result.scores =
      engine_->score(shard.sample_indices, shard.s_val, scoring, [&](size_t done, size_t total) {
        worker_.progress(static_cast<uint32_t>(done));
        if (params_.die_after_chunks > 0 && done >= static_cast<size_t>(params_.die_after_chunks) &&
            done < total) {
          ROS_WARN_STREAM("influence_worker " << worker_id
                                              << ": die_after_chunks = " << params_.die_after_chunks
                                              << ": exiting in the middle of a shard");
          std::_Exit(3);  // a crash: no clean-up, no more heartbeats, no result
        }
        if (params_.chunk_delay > 0) worker_.pause(params_.chunk_delay);
        if (!ros::ok()) throw std::runtime_error("shutting down");
      });
  submit.request.result.worker_id = worker_id;
  submit.request.result.job_id = shard.job_id;
  submit.request.result.shard_id = shard.shard_id;
  submit.request.result.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ros::ServiceClient client =
      worker_.nodeHandle().serviceClient<ftncfm_msgs::SubmitShard>(worker_.service("submit_shard"));
  if (!client.call(submit)) throw std::runtime_error("SubmitShard call failed");
  if (!submit.response.accepted) {
    ROS_WARN_STREAM("influence_worker " << worker_id << ": shard " << shard.shard_id
                                        << " not accepted: " << submit.response.reason);
  }
}

}  // namespace ftncfm::influence
