#include "ftncfm_models/feature_node.h"

#include <chrono>
#include <stdexcept>

#include "ftncfm_models/policy_model.h"
#include "ftncfm_ros/conversions.h"
#include "ftncfm_ros/parameter.h"

namespace ftncfm::models {
namespace {

int positiveInt(const ros::NodeHandle& nh, const std::string& name, int fallback) {
  return ftncfm_ros::getPositiveParam(nh, name, fallback);
}

}  // namespace

FeatureNodeParams FeatureNodeParams::loadFromROS(const ros::NodeHandle& nh) {
  FeatureNodeParams p;
  p.chunk_size =
      static_cast<uint32_t>(positiveInt(nh, "chunk_size", static_cast<int>(p.chunk_size)));
  p.threads = positiveInt(nh, "threads", p.threads);
  p.queue_size = positiveInt(nh, "queue_size", p.queue_size);
  return p;
}

ftncfm_msgs::FeatureChunk toRos(const FeatureSet& set, size_t index, const ros::Time& stamp) {
  const FeatureChunkData& chunk = set.chunks.at(index);
  ftncfm_msgs::FeatureChunk msg;
  msg.header.stamp = stamp;
  msg.dataset_id = set.dataset_id;
  msg.model_id = set.model_id;
  msg.chunk_index = chunk.index;
  msg.chunk_count = static_cast<uint32_t>(set.chunks.size());
  msg.total_samples = set.total_samples;
  msg.dimension = set.dimension;
  msg.features.resize(chunk.h.size());
  for (size_t i = 0; i < chunk.h.size(); ++i) {
    msg.features[i].id = ftncfm_ros::toRos(chunk.ids[i]);
    msg.features[i].task = chunk.tasks[i];
    msg.features[i].h = chunk.h[i];
  }
  return msg;
}

FeatureNode::FeatureNode(ros::NodeHandle& private_nh, const FeatureNodeParams& params)
    : params_(params),
      features_pub_(private_nh.advertise<ftncfm_msgs::FeatureChunk>(
          "features", static_cast<uint32_t>(params.queue_size), true)),
      chunk_service_(
          private_nh.advertiseService("get_feature_chunk", &FeatureNode::getChunk, this)),
      server_(private_nh, "compute_features",
              [this](const auto& goal, const auto& progress, const auto& cancel) {
                return run(goal, progress, cancel);
              }) {
  setTorchThreads(params_.threads);
  server_.status().idle("waiting for a ComputeFeatures goal");
}

ftncfm_msgs::ComputeFeaturesResult FeatureNode::run(const ftncfm_msgs::ComputeFeaturesGoal& goal,
                                                    const ProgressSink& progress,
                                                    const CancelToken& cancel) {
  const auto start = std::chrono::steady_clock::now();
  FeatureJobSpec spec;
  spec.dataset_path = goal.dataset_path;
  spec.model_path = goal.model_path;
  spec.chunk_size = goal.chunk_size > 0 ? goal.chunk_size : params_.chunk_size;
  auto set = std::make_shared<const FeatureSet>(computeFeatureSet(spec, progress, cancel));
  cancel.throwIfCancelled();  // last point at which a cancel leaves the previous set in place
  const ros::Time stamp = ros::Time::now();
  {
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = set;
    stamp_ = stamp;
  }
  for (size_t i = 0; i < set->chunks.size(); ++i) features_pub_.publish(toRos(*set, i, stamp));
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  ROS_INFO_STREAM("feature_node: " << set->total_samples << " features of dimension "
                                   << set->dimension << " (data set " << set->dataset_id
                                   << ", model " << set->model_id << ") in " << set->chunks.size()
                                   << " chunks, " << seconds << " s");
  ftncfm_msgs::ComputeFeaturesResult result;
  result.dataset_id = set->dataset_id;
  result.model_id = set->model_id;
  result.chunk_count = static_cast<uint32_t>(set->chunks.size());
  result.total_samples = set->total_samples;
  result.dimension = set->dimension;
  result.seconds = seconds;
  return result;
}

bool FeatureNode::getChunk(ftncfm_msgs::GetFeatureChunk::Request& req,
                           ftncfm_msgs::GetFeatureChunk::Response& res) {
  std::shared_ptr<const FeatureSet> set;
  ros::Time stamp;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    set = latest_;
    stamp = stamp_;
  }
  if (!set) {
    res.success = false;
    res.error = "no feature set yet: send a ComputeFeatures goal first";
  } else if (req.chunk_index >= set->chunks.size()) {
    res.success = false;
    res.error = "chunk_index " + std::to_string(req.chunk_index) + " >= chunk_count " +
                std::to_string(set->chunks.size());
  } else {
    res.success = true;
    res.chunk = toRos(*set, req.chunk_index, stamp);
  }
  return true;  // the answer is in success/error; false would hide the error text from clients
}

}  // namespace ftncfm::models
