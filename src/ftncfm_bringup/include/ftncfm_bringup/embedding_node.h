// embedding_node (docs/rviz.md): the feature embedding for rviz. Takes the real samples' feature
// set (FeatureChunk on ~real_features, missing chunks fetched from ~feature_service), the weights
// (InfluenceRecordArray on ~records) and the synthetic samples' features (FeatureChunk on
// ~synthetic_features); fits the PCA once on the first complete real set and republishes, latched,
// ~embedding, ~elites, ~synthetic (PointCloud2), ~task_weight_bars (MarkerArray) and
// ~task_weights (TaskWeightSummary) whenever an input changes.
#pragma once

#include <ftncfm_msgs/FeatureChunk.h>
#include <ftncfm_msgs/InfluenceRecordArray.h>
#include <ros/ros.h>

#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "ftncfm_bringup/embedding_pca.h"
#include "ftncfm_bringup/embedding_scene.h"
#include "ftncfm_ros/status_publisher.h"

namespace ftncfm::bringup {

// The chunks of one feature set (one header stamp); a newer stamp starts over.
class FeatureSetAssembler {
 public:
  // Returns true when this chunk completed the set.
  bool add(const ftncfm_msgs::FeatureChunk& chunk);
  bool complete() const { return count_ > 0 && chunks_.size() == count_; }
  std::vector<uint32_t> missing() const;
  std::vector<EmbeddingFeature> features() const;  // in chunk order; empty until complete

 private:
  ros::Time stamp_;
  uint32_t count_ = 0;
  std::map<uint32_t, ftncfm_msgs::FeatureChunk> chunks_;
};

std::string sampleKey(const std::string& bag, uint32_t episode, uint32_t step);

class EmbeddingNode {
 public:
  explicit EmbeddingNode(ros::NodeHandle& private_nh);

 private:
  void onRealChunk(const ftncfm_msgs::FeatureChunk::ConstPtr& chunk);
  void onSyntheticChunk(const ftncfm_msgs::FeatureChunk::ConstPtr& chunk);
  void onRecords(const ftncfm_msgs::InfluenceRecordArray::ConstPtr& records);
  void fetchMissing();  // the latched topic keeps only the last chunk
  void publish();       // with mutex_ held

  ros::NodeHandle nh_;
  std::string frame_id_, feature_service_;
  double scale_, bar_height_;
  std::mutex mutex_;
  FeatureSetAssembler real_, synthetic_;
  std::optional<EmbeddingPca> pca_;
  std::map<std::string, SampleWeight> weights_;
  ftncfm_ros::StatusPublisher status_;
  ros::Publisher embedding_pub_, elites_pub_, synthetic_pub_, bars_pub_, summary_pub_;
  ros::Subscriber real_sub_, synthetic_sub_, records_sub_;
};

}  // namespace ftncfm::bringup
