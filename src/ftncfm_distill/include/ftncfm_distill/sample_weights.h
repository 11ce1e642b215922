// Stage 3's weights: per-sample values read from a stage-1 influence results file
// (docs/influence.md, "Results file") and turned into sampling probabilities (docs/algorithm.md,
// "Weights to sampling probabilities"). Torch-free.
#pragma once

#include <map>
#include <string>
#include <vector>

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

// The default mapping of one group of N weights (stage 3 applies it per task, see docs/distill.md):
//   p_i = max(w_i, 0) / sum_j max(w_j, 0)      (uniform 1/N when every w_j <= 0)
//   p_i <- (1 - gamma) p_i + gamma / N
// Sums to 1; every p_i >= gamma / N. Throws std::invalid_argument on gamma outside [0, 1] or a
// non-finite weight; empty in, empty out.
std::vector<double> samplingProbabilities(const std::vector<double>& weights, double gamma = 0.05);

}  // namespace distill
}  // namespace ftncfm
