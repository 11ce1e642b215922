// For each synthetic sample, the nearest real sample of its task in (normalized) feature space:
// what the coreset manifest records so a synthetic sample can be traced back to the recording.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <vector>

namespace ftncfm {
namespace distill {

struct NearestReal {
  std::vector<int64_t> rows;      // row of the nearest real sample, per synthetic sample
  std::vector<double> distances;  // Euclidean distance between the two feature vectors
};

// synthetic [M, D] and real [N, D] features (compared as given); real rows are scanned in chunks
// of chunk rows so memory stays O(M * chunk). Of exactly tied rows one is reported.
NearestReal nearestReal(const at::Tensor& synthetic, const at::Tensor& real, int64_t chunk = 4096);

}  // namespace distill
}  // namespace ftncfm
