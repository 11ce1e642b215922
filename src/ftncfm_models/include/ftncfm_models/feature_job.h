// The features h = [e ; normalized A] of every sample of a data set under one model, in chunks, for
// feature_node (ROS-free). Chunk k holds samples [k * chunk_size, (k + 1) * chunk_size) in data set
// order; each chunk is computed as one batch.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_core/progress.h"
#include "ftncfm_core/sample.h"

namespace ftncfm::models {

struct FeatureJobSpec {
  std::string dataset_path;  // data set cache
  std::string model_path;    // policy checkpoint
  uint32_t chunk_size = 256;
};

struct FeatureChunkData {
  uint32_t index = 0;
  std::vector<SampleId> ids;
  std::vector<std::string> tasks;
  std::vector<std::vector<float>> h;  // one row per sample, `dimension` long
};

struct FeatureSet {
  std::string dataset_id;  // checksum of the data set cache
  std::string model_id;    // checksum of the checkpoint file (fileChecksum)
  uint32_t dimension = 0;  // d_model + action_dim
  uint32_t total_samples = 0;
  uint32_t chunk_size = 0;
  std::vector<FeatureChunkData> chunks;
};

// Reports stage "features" (done / total samples) after every chunk; throws Cancelled between
// chunks when `cancel` is set, std::invalid_argument / std::runtime_error naming the field or file.
FeatureSet computeFeatureSet(const FeatureJobSpec& spec, const ProgressSink& progress,
                             const CancelToken& cancel);

}  // namespace ftncfm::models
