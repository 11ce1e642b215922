// Weights to sampling probabilities (docs/algorithm.md, "Weights to sampling probabilities"): the
// one mapping stage 2 (which publishes p with its refined weights) and stage 3 (which samples the
// real side by p) share. Torch-free, ROS-free.
#pragma once

#include <vector>

namespace ftncfm {

// The default mapping of one group of N weights (applied per task):
//   p_i = max(w_i, 0) / sum_j max(w_j, 0)      (uniform 1/N when every w_j <= 0)
//   p_i <- (1 - gamma) p_i + gamma / N
// Sums to 1; every p_i >= gamma / N. Throws std::invalid_argument on gamma outside [0, 1] or a
// non-finite weight; empty in, empty out.
std::vector<double> samplingProbabilities(const std::vector<double>& weights, double gamma = 0.05);

}  // namespace ftncfm
