// The frozen feature network h = Phi(V, L, S, A) = [e ; normalized A] (docs/algorithm.md,
// Representation): the guide model's encoder by default. Distillation calls it on real samples
// (once) and on synthetic minibatches (every iteration); gradients flow to its inputs, never into
// its parameters.
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ftncfm {
namespace distill {

class FeatureNetwork {
 public:
  virtual ~FeatureNetwork() = default;

  // D, the width of features().
  virtual int64_t featureDim() const = 0;

  // images [B, 3, H, W] float in [0, 1], states [B, S], actions [B, A] (raw units; the network
  // normalizes them as its training did) and the task index (the adapter maps it to the task's
  // instruction) -> h [B, D]. Must be deterministic (evaluation mode, no dropout) and
  // differentiable in images, states and actions. Rows are independent samples.
  virtual at::Tensor features(const at::Tensor& images, const at::Tensor& states,
                              const at::Tensor& actions, int64_t task) = 0;

  // The same with one instruction per row (B of them): the phrasing each row stands for, since a
  // task is recorded in several. A network without language ignores them (this default).
  virtual at::Tensor featuresWithInstructions(const at::Tensor& images, const at::Tensor& states,
                                              const at::Tensor& actions, int64_t task,
                                              const std::vector<std::string>& /*instructions*/) {
    return features(images, states, actions, task);
  }

  // Every parameter tensor: the distiller sets requires_grad(false) on them so no gradient is
  // accumulated into the network (empty for a network without parameters).
  virtual std::vector<at::Tensor> parameters() const = 0;
};

}  // namespace distill
}  // namespace ftncfm
