// ROS front of the features h = [e ; normalized A]: the ComputeFeatures action (~compute_features)
// computes every sample's h off the callback thread (computeFeatureSet), then publishes the whole
// set as ftncfm_msgs/FeatureChunk messages on ~features (latched, so a late subscriber gets the
// last chunk and with it chunk_count) and serves any chunk of it through ~get_feature_chunk until
// the next goal succeeds. Parameters: config/feature.yaml; docs/interfaces.md.
#pragma once

#include <ftncfm_msgs/ComputeFeaturesAction.h>
#include <ftncfm_msgs/FeatureChunk.h>
#include <ftncfm_msgs/GetFeatureChunk.h>
#include <ros/ros.h>

#include <memory>
#include <mutex>

#include "ftncfm_models/feature_job.h"
#include "ftncfm_ros/job_action_server.h"

namespace ftncfm::models {

struct FeatureNodeParams {
  uint32_t chunk_size = 256;  // samples per FeatureChunk (a goal's chunk_size > 0 replaces it)
  int threads = 1;            // torch threads
  int queue_size = 1000;      // chunks queued per subscriber of ~features before the oldest drop

  // Reads the private parameters of nh; throws std::invalid_argument naming a bad one.
  static FeatureNodeParams loadFromROS(const ros::NodeHandle& nh);
};

// Chunk `index` of `set` as its message, stamped `stamp` (the same for every chunk of a set).
ftncfm_msgs::FeatureChunk toRos(const FeatureSet& set, size_t index, const ros::Time& stamp);

class FeatureNode {
 public:
  FeatureNode(ros::NodeHandle& private_nh, const FeatureNodeParams& params);

 private:
  ftncfm_msgs::ComputeFeaturesResult run(const ftncfm_msgs::ComputeFeaturesGoal& goal,
                                         const ProgressSink& progress, const CancelToken& cancel);
  bool getChunk(ftncfm_msgs::GetFeatureChunk::Request& req,
                ftncfm_msgs::GetFeatureChunk::Response& res);

  FeatureNodeParams params_;
  std::mutex mutex_;  // guards latest_ and stamp_ (action thread vs service callbacks)
  std::shared_ptr<const FeatureSet> latest_;
  ros::Time stamp_;
  ros::Publisher features_pub_;
  ros::ServiceServer chunk_service_;
  ftncfm_ros::JobActionServer<ftncfm_msgs::ComputeFeaturesAction> server_;
};

}  // namespace ftncfm::models
