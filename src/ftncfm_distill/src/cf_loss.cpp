#include "ftncfm_distill/cf_loss.h"

#include <ATen/ATen.h>

#include <stdexcept>

namespace ftncfm {
namespace distill {
namespace {

void checkFeatures(const at::Tensor& features, const at::Tensor& frequencies) {
  if (features.dim() != 2 || frequencies.dim() != 2 || features.size(1) != frequencies.size(1)) {
    throw std::invalid_argument("CF: features [n, D] and frequencies [K, D] must share D");
  }
  if (features.size(0) == 0) throw std::invalid_argument("CF: no features");
}

}  // namespace

at::Tensor normalizeFeatures(const at::Tensor& features) {
  return features / features.norm(2, {1}, /*keepdim=*/true).clamp_min(1e-12);
}

CharacteristicFunction characteristicFunction(const at::Tensor& features,
                                              const at::Tensor& frequencies,
                                              const at::Tensor& weights) {
  checkFeatures(features, frequencies);
  const at::Tensor projection = features.matmul(frequencies.t());  // [n, K] = t_k^T h_i
  const at::Tensor cosine = projection.cos();
  const at::Tensor sine = projection.sin();
  if (!weights.defined()) return {cosine.mean(0), sine.mean(0)};
  if (weights.dim() != 1 || weights.size(0) != features.size(0)) {
    throw std::invalid_argument("CF: weights must be [n] for features [n, D]");
  }
  const at::Tensor w = weights.to(features.scalar_type());
  return {w.matmul(cosine), w.matmul(sine)};
}

CfTerms cfTerms(const CharacteristicFunction& real, const CharacteristicFunction& synthetic) {
  const at::Tensor real_norm = (real.re * real.re + real.im * real.im).sqrt();
  const at::Tensor synthetic_norm =
      (synthetic.re * synthetic.re + synthetic.im * synthetic.im).sqrt();
  const at::Tensor amp_diff = real_norm - synthetic_norm;
  return {amp_diff * amp_diff,
          2 * (real_norm * synthetic_norm - real.re * synthetic.re - real.im * synthetic.im)};
}

at::Tensor cfLoss(const CharacteristicFunction& real, const CharacteristicFunction& synthetic,
                  const CfLossParams& params) {
  const CfTerms terms = cfTerms(real, synthetic);
  return (params.alpha * terms.amp + params.beta * terms.pha.clamp_min(params.phase_clamp))
      .sqrt()
      .mean();
}

at::Tensor normalizeProbabilities(const at::Tensor& probabilities) {
  if (probabilities.dim() != 1) throw std::invalid_argument("probabilities must be [n]");
  if (probabilities.lt(0).any().item<bool>()) {
    throw std::invalid_argument("probabilities must be >= 0");
  }
  const at::Tensor total = probabilities.sum();
  if (!(total.item<double>() > 0.0)) throw std::invalid_argument("probabilities sum to 0");
  return probabilities / total;
}

at::Tensor sampleByProbability(const at::Tensor& probabilities, int64_t count,
                               at::Generator generator) {
  const at::Tensor cpu = probabilities.to(at::kCPU, at::kDouble);
  return at::multinomial(cpu, count, /*replacement=*/true, generator).to(probabilities.device());
}

at::Tensor weightedCfLoss(const at::Tensor& real_features, const at::Tensor& probabilities,
                          const at::Tensor& synthetic_features, const at::Tensor& frequencies,
                          const CfLossParams& params) {
  const CharacteristicFunction real = characteristicFunction(
      normalizeFeatures(real_features), frequencies, normalizeProbabilities(probabilities));
  return cfLoss(real, characteristicFunction(normalizeFeatures(synthetic_features), frequencies),
                params);
}

at::Tensor sampledCfLoss(const at::Tensor& real_features, const at::Tensor& probabilities,
                         const at::Tensor& synthetic_features, const at::Tensor& frequencies,
                         int64_t real_batch, at::Generator generator, const CfLossParams& params) {
  const at::Tensor rows = sampleByProbability(probabilities, real_batch, std::move(generator));
  return plainCfLoss(real_features.index_select(0, rows), synthetic_features, frequencies, params);
}

at::Tensor plainCfLoss(const at::Tensor& real_features, const at::Tensor& synthetic_features,
                       const at::Tensor& frequencies, const CfLossParams& params) {
  return cfLoss(characteristicFunction(normalizeFeatures(real_features), frequencies),
                characteristicFunction(normalizeFeatures(synthetic_features), frequencies), params);
}

}  // namespace distill
}  // namespace ftncfm
