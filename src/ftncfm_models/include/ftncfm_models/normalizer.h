// Per-dimension standardization of states and actions: x_norm = (x - mean) / std.
#pragma once

#include <cstddef>
#include <vector>

namespace ftncfm::models {

struct Normalizer {
  std::vector<float> mean;
  std::vector<float> std;  // never below min_std, so constant dimensions stay finite

  // Mean and population standard deviation of the rows; throws on no rows or ragged rows.
  static Normalizer fit(const std::vector<const std::vector<float>*>& rows, float min_std = 1e-3f);
  size_t size() const { return mean.size(); }
  std::vector<float> normalize(const std::vector<float>& x) const;
  std::vector<float> denormalize(const std::vector<float>& x) const;
};

}  // namespace ftncfm::models
