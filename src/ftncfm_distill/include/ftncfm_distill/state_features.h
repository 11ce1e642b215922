// A parameter-free FeatureNetwork whose features are the states themselves (h = s, D = S). It lets
// the loss and the loop run at chosen sizes without a trained encoder: the bench and the Python
// parity test use it, and it is a handy probe when debugging an adapter.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <vector>

#include "ftncfm_distill/feature_network.h"

namespace ftncfm {
namespace distill {

class StateFeatures : public FeatureNetwork {
 public:
  explicit StateFeatures(int64_t dim) : dim_(dim) {}
  int64_t featureDim() const override { return dim_; }
  at::Tensor features(const at::Tensor& /*images*/, const at::Tensor& states,
                      const at::Tensor& /*actions*/, int64_t /*task*/) override {
    return states;
  }
  std::vector<at::Tensor> parameters() const override { return {}; }

 private:
  int64_t dim_;
};

}  // namespace distill
}  // namespace ftncfm
