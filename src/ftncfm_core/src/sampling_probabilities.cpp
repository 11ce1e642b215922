#include "ftncfm_core/sampling_probabilities.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ftncfm {
namespace {

// Nonnegative scores of one group by the mapping; all zero means "no preference" (uniform).
std::vector<double> mappedScores(const std::vector<double>& w,
                                 const ProbabilityMappingParams& params) {
  const size_t n = w.size();
  std::vector<double> s(n, 0.0);
  switch (params.mapping) {
    case ProbabilityMapping::kClip:
      for (size_t i = 0; i < n; ++i) s[i] = std::max(w[i], 0.0);
      break;
    case ProbabilityMapping::kShiftMin: {
      const double lowest = *std::min_element(w.begin(), w.end());
      for (size_t i = 0; i < n; ++i) s[i] = w[i] - lowest;
      break;
    }
    case ProbabilityMapping::kSoftmax: {
      double mean = 0.0;
      for (double v : w) mean += v;
      mean /= static_cast<double>(n);
      double variance = 0.0;
      for (double v : w) variance += (v - mean) * (v - mean);
      const double std_dev = std::sqrt(variance / static_cast<double>(n));
      if (!(std_dev > 0.0)) break;
      // Shifted by the maximum so the largest score is exp(0) = 1: no overflow.
      const double highest = *std::max_element(w.begin(), w.end());
      for (size_t i = 0; i < n; ++i)
        s[i] = std::exp((w[i] - highest) / (params.temperature * std_dev));
      break;
    }
  }
  return s;
}

}  // namespace

ProbabilityMapping parseProbabilityMapping(const std::string& name) {
  if (name == "clip") return ProbabilityMapping::kClip;
  if (name == "shift_min") return ProbabilityMapping::kShiftMin;
  if (name == "softmax") return ProbabilityMapping::kSoftmax;
  throw std::invalid_argument("unknown probability mapping '" + name +
                              "' (expected clip, shift_min or softmax)");
}

std::string toString(ProbabilityMapping mapping) {
  switch (mapping) {
    case ProbabilityMapping::kClip:
      return "clip";
    case ProbabilityMapping::kShiftMin:
      return "shift_min";
    case ProbabilityMapping::kSoftmax:
      return "softmax";
  }
  return "clip";
}

void validate(const ProbabilityMappingParams& params) {
  if (!(params.gamma >= 0.0 && params.gamma <= 1.0)) {
    throw std::invalid_argument("uniform floor gamma must lie in [0, 1], got " +
                                std::to_string(params.gamma));
  }
  if (!(params.temperature > 0.0 && std::isfinite(params.temperature))) {
    throw std::invalid_argument("temperature must be positive, got " +
                                std::to_string(params.temperature));
  }
}

std::vector<double> samplingProbabilities(const std::vector<double>& weights,
                                          const ProbabilityMappingParams& params) {
  validate(params);
  const size_t n = weights.size();
  if (n == 0) return {};
  for (double w : weights) {
    if (!std::isfinite(w)) throw std::invalid_argument("non-finite weight");
  }
  const std::vector<double> scores = mappedScores(weights, params);
  double total = 0.0;
  for (double s : scores) total += s;
  const double uniform = 1.0 / static_cast<double>(n);
  std::vector<double> p(n);
  for (size_t i = 0; i < n; ++i) {
    const double normalized = total > 0.0 ? scores[i] / total : uniform;
    p[i] = (1.0 - params.gamma) * normalized + params.gamma * uniform;
  }
  return p;
}

std::vector<double> samplingProbabilities(const std::vector<double>& weights, double gamma) {
  ProbabilityMappingParams params;
  params.gamma = gamma;
  return samplingProbabilities(weights, params);
}

}  // namespace ftncfm
