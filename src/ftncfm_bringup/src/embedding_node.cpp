#include "ftncfm_bringup/embedding_node.h"

#include <ftncfm_msgs/GetFeatureChunk.h>
#include <ftncfm_msgs/TaskWeightSummary.h>
#include <sensor_msgs/PointCloud2.h>
#include <visualization_msgs/MarkerArray.h>

#include "ftncfm_bringup/embedding_messages.h"

namespace ftncfm::bringup {

std::string sampleKey(const std::string& bag, uint32_t episode, uint32_t step) {
  return bag + "/" + std::to_string(episode) + "/" + std::to_string(step);
}

bool FeatureSetAssembler::add(const ftncfm_msgs::FeatureChunk& chunk) {
  if (chunk.chunk_count == 0 || chunk.chunk_index >= chunk.chunk_count) return false;
  if (chunk.header.stamp != stamp_ || chunk.chunk_count != count_) {
    if (chunk.header.stamp < stamp_) return false;  // a chunk of an older set
    stamp_ = chunk.header.stamp;
    count_ = chunk.chunk_count;
    chunks_.clear();
  }
  const bool was_complete = complete();
  chunks_[chunk.chunk_index] = chunk;
  return !was_complete && complete();
}

std::vector<uint32_t> FeatureSetAssembler::missing() const {
  std::vector<uint32_t> out;
  for (uint32_t i = 0; i < count_; ++i) {
    if (!chunks_.count(i)) out.push_back(i);
  }
  return out;
}

std::vector<EmbeddingFeature> FeatureSetAssembler::features() const {
  std::vector<EmbeddingFeature> out;
  if (!complete()) return out;
  for (const auto& [index, chunk] : chunks_) {
    for (const auto& f : chunk.features) {
      out.push_back({sampleKey(f.id.bag, f.id.episode, f.id.step), f.task, f.h});
    }
  }
  return out;
}

EmbeddingNode::EmbeddingNode(ros::NodeHandle& private_nh)
    : nh_(private_nh),
      frame_id_(private_nh.param<std::string>("frame_id", "embedding")),
      feature_service_(
          private_nh.param<std::string>("feature_service", "/feature_node/get_feature_chunk")),
      scale_(private_nh.param("scale", 1.0)),
      bar_height_(private_nh.param("bar_height", 1.5)),
      status_(private_nh, "status", ros::this_node::getName()) {
  if (!(scale_ > 0.0) || !(bar_height_ > 0.0)) {
    throw std::invalid_argument("embedding_node: ~scale and ~bar_height must be > 0");
  }
  embedding_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("embedding", 1, true);
  elites_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("elites", 1, true);
  synthetic_pub_ = nh_.advertise<sensor_msgs::PointCloud2>("synthetic", 1, true);
  bars_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("task_weight_bars", 1, true);
  summary_pub_ = nh_.advertise<ftncfm_msgs::TaskWeightSummary>("task_weights", 1, true);
  real_sub_ = nh_.subscribe("real_features", 100, &EmbeddingNode::onRealChunk, this);
  synthetic_sub_ = nh_.subscribe("synthetic_features", 100, &EmbeddingNode::onSyntheticChunk, this);
  records_sub_ = nh_.subscribe("records", 2, &EmbeddingNode::onRecords, this);
  status_.idle("waiting for the real samples' features on " + real_sub_.getTopic());
}

void EmbeddingNode::onRealChunk(const ftncfm_msgs::FeatureChunk::ConstPtr& chunk) {
  std::lock_guard<std::mutex> lock(mutex_);
  real_.add(*chunk);
  if (!real_.complete()) fetchMissing();
  if (!real_.complete()) return;
  if (!pca_) {
    try {
      std::vector<std::vector<float>> rows;
      for (const auto& f : real_.features()) rows.push_back(f.h);
      pca_ = EmbeddingPca::fit(rows, scale_);
      ROS_INFO("embedding_node: PCA fitted on %zu real samples (variances %.3g %.3g %.3g)",
               rows.size(), pca_->variances()(0), pca_->variances()(1), pca_->variances()(2));
    } catch (const std::exception& e) {
      status_.failed(e.what());
      ROS_ERROR("embedding_node: %s", e.what());
      return;
    }
  }
  publish();
}

void EmbeddingNode::onSyntheticChunk(const ftncfm_msgs::FeatureChunk::ConstPtr& chunk) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (synthetic_.add(*chunk) && pca_) publish();
}

void EmbeddingNode::onRecords(const ftncfm_msgs::InfluenceRecordArray::ConstPtr& records) {
  std::lock_guard<std::mutex> lock(mutex_);
  weights_.clear();
  for (const auto& r : records->records) {
    weights_[sampleKey(r.id.bag, r.id.episode, r.id.step)] = {r.base_score, r.refined_weight,
                                                              r.elite != 0};
  }
  if (pca_) publish();
}

void EmbeddingNode::fetchMissing() {
  if (feature_service_.empty()) return;
  ros::ServiceClient client = ros::NodeHandle().serviceClient<ftncfm_msgs::GetFeatureChunk>(
      feature_service_);
  if (!client.exists()) return;
  for (uint32_t index : real_.missing()) {
    ftncfm_msgs::GetFeatureChunk call;
    call.request.chunk_index = index;
    if (!client.call(call) || !call.response.success) {
      ROS_WARN("embedding_node: chunk %u from %s: %s", index, feature_service_.c_str(),
               call.response.error.c_str());
      return;
    }
    real_.add(call.response.chunk);
  }
}

void EmbeddingNode::publish() {
  try {
    const EmbeddingScene scene =
        buildEmbeddingScene(*pca_, real_.features(), weights_, synthetic_.features());
    std_msgs::Header header;
    header.stamp = ros::Time::now();
    header.frame_id = frame_id_;
    embedding_pub_.publish(embeddingCloud(scene.real, header));
    elites_pub_.publish(embeddingCloud(scene.elites, header));
    synthetic_pub_.publish(embeddingCloud(scene.synthetic, header));
    bars_pub_.publish(taskWeightBars(scene, header, bar_height_));
    summary_pub_.publish(taskWeightSummary(scene, header));
    Progress progress;
    progress.stage = "embedding";
    progress.done = scene.real.size() - scene.unweighted;
    progress.total = scene.real.size();
    status_.running(progress, std::to_string(scene.real.size()) + " real (" +
                                  std::to_string(scene.elites.size()) + " elites, " +
                                  std::to_string(scene.unweighted) + " without weights), " +
                                  std::to_string(scene.synthetic.size()) + " synthetic samples");
  } catch (const std::exception& e) {
    status_.failed(e.what());
    ROS_ERROR("embedding_node: %s", e.what());
  }
}

}  // namespace ftncfm::bringup
