// Stage 3's weights: per-sample values read from a stage-1 influence results file
// (docs/influence.md, "Results file") and turned into sampling probabilities (docs/algorithm.md,
// "Weights to sampling probabilities"). Torch-free.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "ftncfm_core/sampling_probabilities.h"

namespace ftncfm {
namespace distill {

struct SampleWeights {
  std::string path;
  std::string dataset_id;               // the data set the scores were computed on
  std::string field;                    // the record field read ("base_score" or "refined_weight")
  std::map<std::string, double> by_id;  // sample id "bag/episode/step" -> weight w
};

// Reads `field` of every record of an influence results file (format "ftncfm_influence_results",
// version 1). Throws std::runtime_error naming the file and the problem (missing, not a results
// file, a record without id or field, a non-finite weight, the same id twice) and
// std::invalid_argument on a field other than base_score or refined_weight.
SampleWeights readSampleWeights(const std::string& path, const std::string& field = "base_score");

// The weights-to-probabilities mapping (ftncfm_core/sampling_probabilities.h), applied per task.
using ftncfm::samplingProbabilities;

}  // namespace distill
}  // namespace ftncfm
