#include "ftncfm_models/training_job.h"

#include <optional>

#include <map>
#include <set>
#include <stdexcept>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/job_files.h"

namespace ftncfm::models {

TrainingSet subsetTrainingSet(const Dataset& data, const std::vector<size_t>& subset_indices,
                              const std::vector<SampleId>& subset_ids) {
  if (!subset_indices.empty() && !subset_ids.empty()) {
    throw std::invalid_argument("give the subset by indices or by ids, not both");
  }
  TrainingSet set = TrainingSet::split(data);
  if (subset_indices.empty() && subset_ids.empty()) return set;

  std::vector<size_t> indices = subset_indices;
  if (!subset_ids.empty()) {
    std::map<SampleId, size_t> index_of;
    for (size_t i = 0; i < data.samples.size(); ++i) index_of.emplace(data.samples[i].id, i);
    for (const SampleId& id : subset_ids) {
      const auto found = index_of.find(id);
      if (found == index_of.end()) {
        throw std::invalid_argument("subset id " + id.str() + " is not in the data set");
      }
      indices.push_back(found->second);
    }
  }
  const std::set<size_t> validation(data.validation_indices.begin(), data.validation_indices.end());
  std::set<size_t> seen;
  for (size_t index : indices) {
    const std::string name =
        "subset sample " + std::to_string(index) +
        (index < data.samples.size() ? " (" + data.samples[index].id.str() + ")" : "");
    if (index >= data.samples.size()) {
      throw std::invalid_argument(name + " is out of range: the data set has " +
                                  std::to_string(data.samples.size()) + " samples");
    }
    if (validation.count(index) > 0) {
      throw std::invalid_argument(name + " is in the validation split, which stays held out");
    }
    if (!seen.insert(index).second) throw std::invalid_argument(name + " is given twice");
  }
  set.train_indices = std::move(indices);
  return set;
}

TrainingJobResult runTrainingJob(const TrainingJobSpec& spec, const TrainingCallback& progress,
                                 const CancelToken* cancel) {
  if (spec.dataset_path.empty()) throw std::invalid_argument("dataset_path is empty");
  if (spec.checkpoint_path.empty()) throw std::invalid_argument("checkpoint_path is empty");
  const TrainingConfig config = spec.options.resolved();
  // Missing inputs and outputs that cannot be written are refused now, not after the training.
  requireInputFile("dataset_path", spec.dataset_path);
  if (!spec.validation_dataset_path.empty()) {
    requireInputFile("validation_dataset_path", spec.validation_dataset_path);
  }
  if (!config.resume_from.empty()) requireInputFile("training state", config.resume_from);
  requireWritableFile("checkpoint_path", spec.checkpoint_path);
  if (!config.checkpoint_path.empty()) {
    requireWritableFile("training state", config.checkpoint_path);
  }
  DatasetCacheInfo info;
  const Dataset data = loadDatasetCache(spec.dataset_path, &info);
  std::optional<Dataset> validation;
  DatasetCacheInfo validation_info;
  if (!spec.validation_dataset_path.empty()) {
    if (!spec.subset_indices.empty() || !spec.subset_ids.empty()) {
      throw std::invalid_argument(
          "a validation data set trains on all of dataset_path: give no subset with it");
    }
    validation = loadDatasetCache(spec.validation_dataset_path, &validation_info);
    if (validation->validation_indices.empty()) {
      throw std::invalid_argument("validation data set " + spec.validation_dataset_path +
                                  " has no validation split");
    }
  }
  const TrainingSet set = validation
                              ? TrainingSet::all(data, &*validation)
                              : subsetTrainingSet(data, spec.subset_indices, spec.subset_ids);
  TrainingJobResult result{train(set, config, progress, cancel), info.id, validation_info.id,
                           set.train_indices.size()};
  result.training.model.save(spec.checkpoint_path);
  return result;
}

}  // namespace ftncfm::models
