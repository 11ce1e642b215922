#include "ftncfm_contrast/refinement.h"

#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>

#include "ftncfm_core/sampling_probabilities.h"

namespace ftncfm::contrast {
namespace {

void requireFinite(double value, const std::string& what) {
  if (!std::isfinite(value)) throw std::invalid_argument("refinement: non-finite " + what);
}

}  // namespace

RefinedWeights refineWeights(const std::vector<double>& base_scores,
                             const std::vector<EliteContrast>& elites,
                             const RefinementParams& params) {
  if (!(params.beta >= 0.0) || !std::isfinite(params.beta)) {
    throw std::invalid_argument("refinement: beta must be finite and >= 0");
  }
  for (double s : base_scores) requireFinite(s, "base score");
  RefinedWeights out;
  out.weights = base_scores;
  std::vector<double> difference;
  std::vector<bool> seen(base_scores.size(), false);
  for (const EliteContrast& e : elites) {
    if (e.sample >= base_scores.size()) {
      throw std::invalid_argument("refinement: elite index " + std::to_string(e.sample) +
                                  " >= " + std::to_string(base_scores.size()) + " samples");
    }
    if (seen[e.sample]) {
      throw std::invalid_argument("refinement: elite " + std::to_string(e.sample) + " given twice");
    }
    seen[e.sample] = true;
    if (e.score_contrast.empty()) {
      throw std::invalid_argument("refinement: elite " + std::to_string(e.sample) +
                                  " has no counterexample score");
    }
    requireFinite(e.score_i, "Score_i");
    for (double c : e.score_contrast) requireFinite(c, "Score_c");
    const double score_c =
        std::accumulate(e.score_contrast.begin(), e.score_contrast.end(), 0.0) /
        static_cast<double>(e.score_contrast.size());
    difference.push_back(e.score_i - score_c);
  }
  if (params.normalize_delta && !difference.empty()) {
    double squares = 0.0;
    for (double d : difference) squares += d * d;
    const double rms = std::sqrt(squares / static_cast<double>(difference.size()));
    if (rms > 0.0) out.sigma = rms;  // all differences 0: every delta is 0 anyway
  }
  for (size_t k = 0; k < elites.size(); ++k) {
    const double delta = difference[k] / out.sigma;
    const double factor = 1.0 + std::tanh(params.beta * delta);
    out.delta.push_back(delta);
    out.factor.push_back(factor);
    out.weights[elites[k].sample] = base_scores[elites[k].sample] * factor;
  }
  return out;
}

std::vector<double> taskProbabilities(const std::vector<double>& weights,
                                      const std::vector<std::string>& tasks, double gamma) {
  if (weights.size() != tasks.size()) {
    throw std::invalid_argument("taskProbabilities: " + std::to_string(weights.size()) +
                                " weights but " + std::to_string(tasks.size()) + " tasks");
  }
  std::map<std::string, std::vector<size_t>> members;
  for (size_t i = 0; i < tasks.size(); ++i) members[tasks[i]].push_back(i);
  std::vector<double> p(weights.size(), 0.0);
  for (const auto& [task, indices] : members) {
    std::vector<double> w;
    for (size_t i : indices) w.push_back(weights[i]);
    const std::vector<double> q = samplingProbabilities(w, gamma);
    for (size_t k = 0; k < indices.size(); ++k) p[indices[k]] = q[k];
  }
  return p;
}

}  // namespace ftncfm::contrast
