// ROS front of Stage 1: the ScoreInfluence action. The job (InfluenceScoringJob) loads the data
// and the guide model and solves s_val on the action thread; influence_worker nodes then pull
// shards (~request_shard), download the files they need by checksum (~fetch_blob), send
// heartbeats (~heartbeats) and deliver scores (~submit_shard). Results: an atomically written JSON
// file, latched ~records (InfluenceRecordArray) and ~summary (InfluenceSummary). Parameters:
// config/influence_coordinator.yaml; protocol: docs/influence.md.
#pragma once

#include <ftncfm_msgs/RequestShard.h>
#include <ftncfm_msgs/ScoreInfluenceAction.h>
#include <ftncfm_msgs/SubmitShard.h>
#include <ftncfm_msgs/WorkerHeartbeat.h>
#include <ros/ros.h>

#include <map>
#include <memory>
#include <mutex>
#include <string>

#include "ftncfm_influence/influence_job.h"
#include "ftncfm_influence/influence_journal.h"
#include "ftncfm_ros/blob_transfer.h"
#include "ftncfm_ros/job_action_server.h"

namespace ftncfm::influence {

struct InfluenceCoordinatorParams {
  InfluenceJobParams defaults;      // LiSSA, chunking, elites, heartbeat timeout (goal 0 = these)
  double no_worker_timeout = 60.0;  // s without any live worker while shards are open -> abort
  double retry_after = 0.5;         // s a worker waits when no shard is free
  uint32_t max_blob_piece_bytes = 8u << 20;  // upper bound of one FetchBlob answer
  int threads = 1;                           // torch threads for s_val

  // Reads the private parameters of nh; throws std::invalid_argument on bad values.
  static InfluenceCoordinatorParams loadFromROS(const ros::NodeHandle& nh);
};

class InfluenceCoordinator {
 public:
  InfluenceCoordinator(ros::NodeHandle& private_nh, const InfluenceCoordinatorParams& params);

 private:
  ftncfm_msgs::ScoreInfluenceResult run(const ftncfm_msgs::ScoreInfluenceGoal& goal,
                                        const ProgressSink& progress, const CancelToken& cancel);
  InfluenceJobParams jobParams(const ftncfm_msgs::ScoreInfluenceGoal& goal) const;
  void publishResults(const InfluenceResults& results, const std::string& path);
  uint64_t samplesInFlight() const;  // call with mutex_ held

  bool requestShard(ftncfm_msgs::RequestShard::Request& req,
                    ftncfm_msgs::RequestShard::Response& res);
  bool submitShard(ftncfm_msgs::SubmitShard::Request& req, ftncfm_msgs::SubmitShard::Response& res);
  void onHeartbeat(const ftncfm_msgs::WorkerHeartbeat::ConstPtr& msg);

  InfluenceCoordinatorParams params_;
  std::mutex mutex_;  // guards everything below, shared by the action thread and the callbacks
  std::shared_ptr<InfluenceScoringJob> job_;  // set only while shards are being scored
  // The job's resume journal (<output_path>.journal): every accepted shard, so a coordinator
  // killed and launched again with the same goal scores only the rest. Set with job_.
  std::shared_ptr<InfluenceJournal> journal_;
  std::string journal_error_;  // a shard that could not be journalled ends the job with this
  std::string job_id_;
  uint64_t job_counter_ = 0;
  std::map<std::string, ftncfm_msgs::WorkerHeartbeat> last_heartbeat_;

  ros::Publisher records_pub_;
  ros::Publisher summary_pub_;
  ros::Subscriber heartbeats_;
  ros::ServiceServer request_shard_;
  ros::ServiceServer submit_shard_;
  ftncfm_ros::BlobServer blobs_;  // ~fetch_blob: the current job's data set and checkpoint
  ftncfm_ros::JobActionServer<ftncfm_msgs::ScoreInfluenceAction> server_;
};

}  // namespace ftncfm::influence
