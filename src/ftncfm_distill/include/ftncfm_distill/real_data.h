// RealTaskData from a data set: per task the TRAINING split only (Dataset::train_indices; the
// validation split never enters the real side), images at the model's input size, and sampling
// probabilities from stage-1 weights (samplingProbabilities per task) or uniform.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_core/dataset.h"
#include "ftncfm_core/sampling_probabilities.h"
#include "ftncfm_distill/real_task_data.h"
#include "ftncfm_distill/sample_weights.h"

namespace ftncfm {
namespace distill {

class GuideFeatures;

enum class RealWeighting {
  kUniform,   // p = 1 / N_t (plain NCFM; no weights needed)
  kWeights,   // p from the weights file, per task (FT-NCFM with base weights)
  kPermuted,  // the same p, permuted within each task by a seeded shuffle (random weights)
};

struct RealDataOptions {
  int image_width = 0;  // the model's input size (> 0); other sizes go through resizeImage
  int image_height = 0;
  RealWeighting weighting = RealWeighting::kUniform;
  const SampleWeights* weights =
      nullptr;  // required unless kUniform; must cover every training sample
  ProbabilityMappingParams probabilities;  // the weights-to-p mapping (samplingProbabilities)
  uint64_t seed = 42;  // kPermuted's shuffle (deriveSeed(seed, kPermuteWeights, t))
};

// The real side of every task, tasks in order of name (task_index = position), rows in data set
// order, plus what the export and the manifest need per row.
struct RealTaskSet {
  // images uint8 [N, 3, H, W], row_instructions filled; features left undefined.
  std::vector<RealTaskData> tasks;
  std::vector<std::vector<size_t>> indices;  // per task: index into data.samples
  std::vector<std::vector<double>> weights;  // per task: w per row (empty: uniform)

  // Training samples per task, for taskBudgets.
  std::vector<int64_t> counts() const;
};

// The instruction a task's synthetic samples carry: the most frequent one among its rows (ties to
// the first seen).
std::string taskInstruction(const std::vector<std::string>& row_instructions);

// Throws std::invalid_argument on a bad option, an empty training split, a weights file for
// another data set (its dataset_id differs from datasetId(data) when dataset_id is given) or a
// training sample the weights file lacks (named).
RealTaskSet buildRealTasks(const Dataset& data, const RealDataOptions& options,
                           const std::string& dataset_id = "");

// Fills tasks[k].features with the network's h of each row under the row's own instruction (as
// the feature job computes it), in chunks, without gradients.
void computeRealFeatures(RealTaskSet& set, GuideFeatures& network, int64_t chunk = 256);
// The same for task k alone (computeRealFeatures runs it for every task).
void computeTaskFeatures(RealTaskSet& set, size_t k, GuideFeatures& network, int64_t chunk = 256);

}  // namespace distill
}  // namespace ftncfm
