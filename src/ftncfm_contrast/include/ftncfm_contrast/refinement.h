// Stage 2's weight refinement (docs/algorithm.md, "Stage 2"; SPEC): for every elite, compare how
// much its original and its counterexample(s) help the task's validation loss,
//   delta_i = (Score_i - Score_c) / sigma,  sigma = RMS of (Score_i - Score_c) over all elites,
//   w_i = Score_base_i * (1 + tanh(beta * delta_i)),
// with Score_i = g_test^T g_i, Score_c = the mean of g_test^T g_contrast over the elite's
// counterexamples; non-elites keep w_i = Score_base_i. Then p per task with the uniform floor.
// Torch-free, ROS-free: the gradients are computed elsewhere.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ftncfm::contrast {

struct RefinementParams {
  double beta = 1.0;            // tanh sharpness (SPEC default); 0 gives w = Score_base
  bool normalize_delta = true;  // divide by sigma (SPEC); false: the raw difference
  double gamma = 0.05;          // uniform floor of the per-task probabilities, [0, 1]
};

struct EliteContrast {
  size_t sample = 0;                   // index into the base scores
  double score_i = 0.0;                // g_test^T g_i
  std::vector<double> score_contrast;  // g_test^T g_contrast, one per counterexample (>= 1)
};

struct RefinedWeights {
  std::vector<double> weights;  // w per sample (the base score for non-elites)
  std::vector<double> delta;    // per elite, in the order given
  std::vector<double> factor;   // per elite: 1 + tanh(beta * delta), in [0, 2]
  double sigma = 1.0;           // the RMS divided by (1 without normalization or when it is 0)
};

// Throws std::invalid_argument on a negative or non-finite beta, an elite index out of range or
// given twice, an elite without counterexample scores, or a non-finite score.
RefinedWeights refineWeights(const std::vector<double>& base_scores,
                             const std::vector<EliteContrast>& elites,
                             const RefinementParams& params = {});

// p over all samples: samplingProbabilities (ftncfm_core) within each task; sums to 1 per task.
std::vector<double> taskProbabilities(const std::vector<double>& weights,
                                      const std::vector<std::string>& tasks, double gamma);

}  // namespace ftncfm::contrast
