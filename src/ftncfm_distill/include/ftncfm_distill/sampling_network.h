// The sampling network psi (the paper's SampleNet, docs/algorithm.md, Stage 3): Gaussian noise [K,
// D] in, frequencies t [K, D] out, through 3 x (Linear(D, D) -> norm), LeakyReLU(0.2) after the
// first two and Tanh at the end. torch::nn stays inside the .cpp.
#pragma once

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ftncfm_distill/distill_params.h"

namespace ftncfm {
namespace distill {

class SamplingNetwork {
 public:
  // Weights drawn like torch.nn.Linear's default (uniform(+-1/sqrt(D)) for weight and bias) from a
  // generator seeded with init_seed; norms start at weight 1, bias 0.
  SamplingNetwork(int64_t dim, PsiNorm norm, uint64_t init_seed, const std::string& device = "cpu");
  ~SamplingNetwork();
  SamplingNetwork(SamplingNetwork&&) noexcept;
  SamplingNetwork& operator=(SamplingNetwork&&) noexcept;

  int64_t dim() const;
  // noise [K, D] -> psi(noise) [K, D] in [-1, 1]; differentiable in the parameters. In BatchNorm
  // mode the module is in training mode (batch statistics over the K rows, running stats updated).
  at::Tensor forward(const at::Tensor& noise);
  // K frequencies: scale * psi(noise) with noise ~ N(0, 1) drawn on the CPU from generator.
  at::Tensor frequencies(int64_t count, double scale, at::Generator generator);

  // Trainable parameters in a fixed order (what the optimizer steps).
  std::vector<at::Tensor> parameters() const;
  // Parameters and buffers (BatchNorm running statistics) by name, for checkpoints.
  std::vector<std::pair<std::string, at::Tensor>> namedState() const;
  // Copies values into the tensors of namedState() (same names and shapes, else throws).
  void loadState(const std::vector<std::pair<std::string, at::Tensor>>& state);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace distill
}  // namespace ftncfm
