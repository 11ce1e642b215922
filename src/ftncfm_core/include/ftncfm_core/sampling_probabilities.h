// Weights to sampling probabilities (docs/algorithm.md, "Weights to sampling probabilities"): the
// one mapping stage 2 (which publishes p with its refined weights) and stage 3 (which samples the
// real side by p) share. Torch-free, ROS-free.
#pragma once

#include <string>
#include <vector>

namespace ftncfm {

// How a group's weights become nonnegative scores before normalization (SPEC.md: the default and
// its two alternatives).
enum class ProbabilityMapping {
  kClip,      // max(w_i, 0); uniform when every w_j <= 0 (the default)
  kShiftMin,  // w_i - min_j w_j; uniform when every w_j is equal
  kSoftmax,   // exp((w_i - max_j w_j) / (temperature * std_j w_j)); uniform when the std is 0
};

// "clip", "shift_min", "softmax"; throws std::invalid_argument on anything else.
ProbabilityMapping parseProbabilityMapping(const std::string& name);
std::string toString(ProbabilityMapping mapping);

struct ProbabilityMappingParams {
  ProbabilityMapping mapping = ProbabilityMapping::kClip;
  double gamma = 0.05;  // uniform floor, [0, 1]
  // kSoftmax only, > 0, in units of the group's weight standard deviation (so it does not depend
  // on the weights' scale): a sample one std above another gets exp(1 / temperature) times its
  // probability before the floor.
  double temperature = 1.0;
};

// Throws std::invalid_argument naming the field: gamma outside [0, 1], or a temperature that is not
// positive and finite (whatever the mapping, so a bad option fails before any work).
void validate(const ProbabilityMappingParams& params);

// The mapping of one group of N weights (applied per task): scores s_i by the mapping, then
//   p_i = s_i / sum_j s_j;  p_i <- (1 - gamma) p_i + gamma / N
// Sums to 1; every p_i >= gamma / N. Throws std::invalid_argument on params that fail validate or
// a non-finite weight; empty in, empty out.
std::vector<double> samplingProbabilities(const std::vector<double>& weights,
                                          const ProbabilityMappingParams& params);
// The default mapping (clip) with floor gamma.
std::vector<double> samplingProbabilities(const std::vector<double>& weights, double gamma = 0.05);

}  // namespace ftncfm
