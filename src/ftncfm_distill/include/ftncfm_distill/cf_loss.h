// The characteristic-function loss of NCFM with the real side weighted by sampling probabilities
// (docs/algorithm.md, Stage 3). Features are L2-normalized; CF(t) = E[exp(i t^T h)]; per frequency
//   amp = (|CF_r| - |CF_s|)^2,  pha = 2 (|CF_r| |CF_s| - Re_r Re_s - Im_r Im_s)  (clamped below),
//   loss = mean_k sqrt(alpha amp_k + beta pha_k).
// ATen only (no torch::nn), differentiable in the features and the frequencies.
#pragma once

#include <ATen/core/Generator.h>
#include <ATen/core/Tensor.h>

#include "ftncfm_distill/distill_params.h"

namespace ftncfm {
namespace distill {

// Real and imaginary parts of a characteristic function at K frequencies, each [K].
struct CharacteristicFunction {
  at::Tensor re;
  at::Tensor im;
};

// h / max(||h||_2, 1e-12) per row (torch.nn.functional.normalize), h [n, D].
at::Tensor normalizeFeatures(const at::Tensor& features);

// CF of features h [n, D] (used as given: normalize first) at frequencies t [K, D]:
// sum_i w_i exp(i t^T h_i) when weights [n] is defined (weights must sum to 1), else the mean.
CharacteristicFunction characteristicFunction(const at::Tensor& features,
                                              const at::Tensor& frequencies,
                                              const at::Tensor& weights = at::Tensor());

// The per-frequency terms, each [K]; pha is NOT clamped here (so amp + pha = |CF_r - CF_s|^2).
struct CfTerms {
  at::Tensor amp;
  at::Tensor pha;
};
CfTerms cfTerms(const CharacteristicFunction& real, const CharacteristicFunction& synthetic);

// mean_k sqrt(alpha amp_k + beta max(pha_k, phase_clamp)): a scalar tensor.
at::Tensor cfLoss(const CharacteristicFunction& real, const CharacteristicFunction& synthetic,
                  const CfLossParams& params = CfLossParams());

// p [n] (>= 0, not all 0) divided by its sum: a task's weights inside its average.
at::Tensor normalizeProbabilities(const at::Tensor& probabilities);

// real_batch indices drawn by p with replacement, on p's device (the draw itself is on the CPU
// with the given generator, so it is the same on every device).
at::Tensor sampleByProbability(const at::Tensor& probabilities, int64_t count,
                               at::Generator generator);

// The whole loss from raw features (normalized here), frequencies t [K, D], CfLossParams:
// - weighted: the real side is sum_i p_i exp(i t^T h_i) with p renormalized to sum 1;
// - sampled: real_batch real samples drawn by p with replacement, then the plain mean;
// - plain: plain NCFM (uniform real side, no weights).
// The synthetic side is always the plain mean.
at::Tensor weightedCfLoss(const at::Tensor& real_features, const at::Tensor& probabilities,
                          const at::Tensor& synthetic_features, const at::Tensor& frequencies,
                          const CfLossParams& params = CfLossParams());
at::Tensor sampledCfLoss(const at::Tensor& real_features, const at::Tensor& probabilities,
                         const at::Tensor& synthetic_features, const at::Tensor& frequencies,
                         int64_t real_batch, at::Generator generator,
                         const CfLossParams& params = CfLossParams());
at::Tensor plainCfLoss(const at::Tensor& real_features, const at::Tensor& synthetic_features,
                       const at::Tensor& frequencies, const CfLossParams& params = CfLossParams());

}  // namespace distill
}  // namespace ftncfm
