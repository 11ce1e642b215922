// A training run as one job, for train_node (ROS-free): load the data set cache, pick the training
// set (the train split or a subset of it), run the library's train() with progress and cancel,
// write the checkpoint. docs/models.md, "Training node".
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ftncfm_core/dataset.h"
#include "ftncfm_core/progress.h"
#include "ftncfm_core/sample.h"
#include "ftncfm_models/training.h"
#include "ftncfm_models/training_options.h"

namespace ftncfm::models {

struct TrainingJobSpec {
  std::string dataset_path;     // data set cache
  std::string checkpoint_path;  // policy checkpoint written when training ends
  // options.config.checkpoint_path is the training state (exact resume; also written on
  // cancel), options.config.resume_from the state to continue from.
  TrainingRunOptions options;
  // Train only on these samples (by index or by id, not both; none = the whole train split).
  // They must not be validation samples: validation stays held out (docs/algorithm.md, Data).
  std::vector<size_t> subset_indices;
  std::vector<SampleId> subset_ids;
  // Non-empty: train on every sample of dataset_path (a coreset: none of it is held out) and
  // validate on this data set's validation split (the source data's held-out episodes). Not
  // together with a subset.
  std::string validation_dataset_path;
};

struct TrainingJobResult {
  TrainingResult training;
  std::string dataset_id;  // checksum of the data set cache
  std::string validation_dataset_id;  // of validation_dataset_path, when given
  size_t train_samples = 0;
};

// The training set of `data` for a subset (see TrainingJobSpec); validation = the validation
// split. Throws std::invalid_argument naming the bad index or id.
TrainingSet subsetTrainingSet(const Dataset& data, const std::vector<size_t>& subset_indices,
                              const std::vector<SampleId>& subset_ids);

// Throws std::invalid_argument / std::runtime_error naming the field or file, and Cancelled when
// `cancel` is set (after writing the training state, when one is configured).
TrainingJobResult runTrainingJob(const TrainingJobSpec& spec, const TrainingCallback& progress,
                                 const CancelToken* cancel);

}  // namespace ftncfm::models
