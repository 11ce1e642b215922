#include "ftncfm_core/sampling_probabilities.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ftncfm {

std::vector<double> samplingProbabilities(const std::vector<double>& weights, double gamma) {
  if (!(gamma >= 0.0 && gamma <= 1.0)) {
    throw std::invalid_argument("uniform floor gamma must lie in [0, 1], got " +
                                std::to_string(gamma));
  }
  const size_t n = weights.size();
  std::vector<double> p(n, 0.0);
  if (n == 0) return p;
  double positive = 0.0;
  for (double w : weights) {
    if (!std::isfinite(w)) throw std::invalid_argument("non-finite weight");
    positive += std::max(w, 0.0);
  }
  const double uniform = 1.0 / static_cast<double>(n);
  for (size_t i = 0; i < n; ++i) {
    const double clipped = positive > 0.0 ? std::max(weights[i], 0.0) / positive : uniform;
    p[i] = (1.0 - gamma) * clipped + gamma * uniform;
  }
  return p;
}

}  // namespace ftncfm
