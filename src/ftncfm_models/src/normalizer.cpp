#include "ftncfm_models/normalizer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace ftncfm::models {

Normalizer Normalizer::fit(const std::vector<const std::vector<float>*>& rows, float min_std) {
  if (rows.empty()) throw std::invalid_argument("Normalizer::fit: no rows");
  const size_t dim = rows.front()->size();
  std::vector<double> sum(dim, 0.0), sum_sq(dim, 0.0);
  for (const auto* row : rows) {
    if (row->size() != dim) {
      throw std::invalid_argument("Normalizer::fit: rows of size " + std::to_string(row->size()) +
                                  " and " + std::to_string(dim));
    }
    for (size_t d = 0; d < dim; ++d) sum[d] += (*row)[d];
  }
  const double n = static_cast<double>(rows.size());
  Normalizer result;
  result.mean.resize(dim);
  result.std.resize(dim);
  for (size_t d = 0; d < dim; ++d) result.mean[d] = static_cast<float>(sum[d] / n);
  // Second pass around the mean: numerically safer than E[x^2] - E[x]^2.
  for (const auto* row : rows) {
    for (size_t d = 0; d < dim; ++d) {
      const double diff = (*row)[d] - result.mean[d];
      sum_sq[d] += diff * diff;
    }
  }
  for (size_t d = 0; d < dim; ++d) {
    result.std[d] = std::max(min_std, static_cast<float>(std::sqrt(sum_sq[d] / n)));
  }
  return result;
}

std::vector<float> Normalizer::normalize(const std::vector<float>& x) const {
  if (x.size() != mean.size()) {
    throw std::invalid_argument("Normalizer: vector of size " + std::to_string(x.size()) +
                                ", expected " + std::to_string(mean.size()));
  }
  std::vector<float> y(x.size());
  for (size_t d = 0; d < x.size(); ++d) y[d] = (x[d] - mean[d]) / std[d];
  return y;
}

std::vector<float> Normalizer::denormalize(const std::vector<float>& x) const {
  if (x.size() != mean.size()) {
    throw std::invalid_argument("Normalizer: vector of size " + std::to_string(x.size()) +
                                ", expected " + std::to_string(mean.size()));
  }
  std::vector<float> y(x.size());
  for (size_t d = 0; d < x.size(); ++d) y[d] = x[d] * std[d] + mean[d];
  return y;
}

}  // namespace ftncfm::models
