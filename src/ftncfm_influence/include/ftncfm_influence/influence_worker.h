// An influence worker: asks the coordinator for a shard, downloads the data set cache and the
// checkpoint by checksum into its own work_dir (once; no shared file system needed), scores the
// shard along the task's s_val and delivers the scores; heartbeats come from a timer meanwhile.
// Parameters: config/influence_worker.yaml; protocol: docs/influence.md.
#pragma once

#include <ftncfm_msgs/RequestShard.h>
#include <ros/ros.h>

#include <memory>
#include <string>

#include "ftncfm_influence/influence_engine.h"
#include "ftncfm_ros/shard_worker.h"

namespace ftncfm::influence {

struct InfluenceWorkerParams {
  ftncfm_ros::ShardWorkerParams worker;  // id, coordinator (/influence_coordinator), work_dir, ...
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

  InfluenceWorkerParams params_;
  ftncfm_ros::ShardWorker worker_;
  std::unique_ptr<InfluenceEngine> engine_;
  std::string engine_key_;  // dataset + model checksums of engine_
};

}  // namespace ftncfm::influence
