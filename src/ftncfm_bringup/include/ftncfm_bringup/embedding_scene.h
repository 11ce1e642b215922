// What the rviz embedding shows (docs/rviz.md), ROS-free: every real sample's h projected by the
// PCA with its weight, base score, task and elite flag; the synthetic samples by the same PCA; and
// each task's share of the weight (the bars).
#pragma once

#include <Eigen/Dense>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "ftncfm_bringup/embedding_pca.h"

namespace ftncfm::bringup {

struct EmbeddingFeature {
  std::string id;  // "bag/episode/step", the key of the weights
  std::string task;
  std::vector<float> h;
};

struct SampleWeight {
  double base_score = 0.0;  // Score_base
  double weight = 0.0;      // refined w_i (= base_score for non-elites and before stage 2)
  bool elite = false;
};

struct EmbeddingPoint {
  Eigen::Vector3f position;
  float weight = 0.f, base_score = 0.f;  // 0 for a sample without a record, and for synthetic ones
  uint32_t task = 0;                     // index into EmbeddingScene::tasks
  bool elite = false;
};

struct TaskWeight {
  std::string task;
  uint32_t samples = 0, elites = 0;
  double weight_sum = 0.0;
  double positive_share = 0.0;  // sum of max(w, 0) over the task / over all tasks (bars' height)
  double mean_base_score = 0.0;  // over the task's samples that have a weight record
};

struct EmbeddingScene {
  std::vector<std::string> tasks;  // sorted; synthetic-only tasks after the real ones
  std::vector<EmbeddingPoint> real, elites, synthetic;
  std::vector<TaskWeight> task_weights;  // one per task, in tasks' order
  size_t unweighted = 0;                 // real samples without a weight record
};

// Throws std::invalid_argument (from the PCA) when a feature has the wrong dimension.
EmbeddingScene buildEmbeddingScene(const EmbeddingPca& pca, const std::vector<EmbeddingFeature>& real,
                                   const std::map<std::string, SampleWeight>& weights,
                                   const std::vector<EmbeddingFeature>& synthetic);

}  // namespace ftncfm::bringup
