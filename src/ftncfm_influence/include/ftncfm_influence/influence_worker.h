// An influence worker: asks the coordinator for a shard, downloads the data set cache and the
// checkpoint by checksum into its own work_dir (once; no shared file system needed), scores the
// shard along the task's s_val and delivers the scores; heartbeats come from a timer meanwhile.
// Parameters: config/influence_worker.yaml; protocol: docs/influence.md.
#pragma once

#include <ftncfm_msgs/RequestShard.h>
#include <ros/ros.h>

#include <atomic>
#include <memory>
#include <mutex>
#include <string>

#include "ftncfm_influence/influence_blob.h"
#include "ftncfm_influence/influence_engine.h"

namespace ftncfm::influence {

struct InfluenceWorkerParams {
  std::string worker_id;                               // default: the node's name
  std::string coordinator = "/influence_coordinator";  // namespace of the coordinator's interfaces
  std::string work_dir;                                // default: $ROS_HOME/ftncfm_influence/<id>
  int threads = 1;                                     // torch threads while scoring
  double heartbeat_rate = 5.0;                         // Hz
  double poll_period = 0.5;              // s between asks when the coordinator is away
  uint32_t blob_piece_bytes = 4u << 20;  // bytes per FetchBlob call
  // Fault injection for tests and demos (0 = off): exit abruptly after this many chunks of a
  // shard (a crash mid-shard), and sleep this long after every chunk (a slow machine).
  int die_after_chunks = 0;
  double chunk_delay = 0.0;

  // Reads the private parameters of nh; throws std::invalid_argument on bad values.
  static InfluenceWorkerParams loadFromROS(const ros::NodeHandle& nh);
};

class InfluenceWorker {
 public:
  InfluenceWorker(ros::NodeHandle& nh, const InfluenceWorkerParams& params);
  // Serves shards until ROS shuts down; callbacks (the heartbeat timer) need a running spinner.
  void run();

 private:
  void scoreAssignment(const ftncfm_msgs::RequestShard::Response& shard);
  std::string fetch(const std::string& checksum, uint64_t bytes);
  void heartbeat(const ros::TimerEvent&);

  InfluenceWorkerParams params_;
  ros::NodeHandle nh_;
  BlobCache cache_;
  ros::Publisher heartbeat_pub_;
  ros::Timer heartbeat_timer_;
  std::unique_ptr<InfluenceEngine> engine_;
  std::string engine_key_;  // dataset + model checksums of engine_

  std::mutex state_mutex_;  // guards the heartbeat fields
  uint8_t state_ = 0;
  std::string job_id_;
  uint32_t shard_id_ = 0;
  uint32_t chunks_done_ = 0;
  uint32_t chunks_total_ = 0;
};

}  // namespace ftncfm::influence
