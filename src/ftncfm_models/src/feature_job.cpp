#include "ftncfm_models/feature_job.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "ftncfm_core/checksum.h"
#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_models/policy_model.h"

namespace ftncfm::models {

FeatureSet computeFeatureSet(const FeatureJobSpec& spec, const ProgressSink& progress,
                             const CancelToken& cancel) {
  if (spec.chunk_size == 0) throw std::invalid_argument("chunk_size must be positive");
  if (spec.dataset_path.empty()) throw std::invalid_argument("dataset_path is empty");
  if (spec.model_path.empty()) throw std::invalid_argument("model_path is empty");
  DatasetCacheInfo info;
  const Dataset data = loadDatasetCache(spec.dataset_path, &info);
  const PolicyModel model = PolicyModel::load(spec.model_path);
  const ModelConfig& config = model.config();
  if (!data.samples.empty()) {
    const Sample& first = data.samples.front();
    if (first.action.size() != static_cast<size_t>(config.action_dim) ||
        first.obs.state.size() != static_cast<size_t>(config.state_dim)) {
      throw std::invalid_argument(
          "model '" + spec.model_path + "' was made for " + std::to_string(config.state_dim) +
          " state and " + std::to_string(config.action_dim) + " action dimensions, data set '" +
          spec.dataset_path + "' has " + std::to_string(first.obs.state.size()) + " and " +
          std::to_string(first.action.size()));
    }
  }

  FeatureSet set;
  set.dataset_id = info.id;
  set.model_id = fileChecksum(spec.model_path);
  set.dimension = static_cast<uint32_t>(config.d_model + config.action_dim);
  set.total_samples = static_cast<uint32_t>(data.samples.size());
  set.chunk_size = spec.chunk_size;
  EtaEstimator eta;
  eta.start();
  for (size_t begin = 0; begin < data.samples.size(); begin += spec.chunk_size) {
    cancel.throwIfCancelled();
    const size_t end = std::min(data.samples.size(), begin + spec.chunk_size);
    std::vector<size_t> indices(end - begin);
    std::iota(indices.begin(), indices.end(), begin);
    FeatureChunkData chunk;
    chunk.index = static_cast<uint32_t>(set.chunks.size());
    chunk.h = model.features(data, indices);
    for (size_t i : indices) {
      chunk.ids.push_back(data.samples[i].id);
      chunk.tasks.push_back(data.samples[i].task);
    }
    set.chunks.push_back(std::move(chunk));
    if (progress) {
      Progress p;
      p.stage = "features";
      p.done = end;
      p.total = data.samples.size();
      p.eta_seconds = eta.etaSeconds(p.done, p.total);
      progress(p);
    }
  }
  return set;
}

}  // namespace ftncfm::models
