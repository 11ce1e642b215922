#include "ftncfm_distill/cf_loss.h"

#include <ATen/ATen.h>
#include <torch/csrc/autograd/custom_function.h>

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

// (Re, Im) of sum_i w_i exp(i t_k^T h_i) with a hand-written backward: autograd would keep the
// projection and run several [n, K] passes with temporaries for cos' and sin'; here the saved
// cos and sin give both input gradients from one [n, K] tensor
//   G_ik = w_i (cos_ik dIm_k - sin_ik dRe_k),  dL/dh = G t,  dL/dt = G^T h,
// which makes the weighted real side's backward about 3x cheaper (a 0.13 s iteration at
// N = 5518, K = 1024, D = 68 becomes about 0.08 s on one core). weights is [n], or [0] for the
// plain mean (w_i = 1/n). Not twice differentiable (nothing here needs that).
class CharacteristicFunctionOp : public torch::autograd::Function<CharacteristicFunctionOp> {
 public:
  static torch::autograd::variable_list forward(torch::autograd::AutogradContext* ctx,
                                                const at::Tensor& features,
                                                const at::Tensor& frequencies,
                                                const at::Tensor& weights) {
    const at::Tensor projection = features.matmul(frequencies.t());  // [n, K] = t_k^T h_i
    const at::Tensor cosine = projection.cos();
    const at::Tensor sine = projection.sin();
    const bool mean = weights.numel() == 0;
    at::Tensor re = mean ? cosine.mean(0) : weights.matmul(cosine);
    at::Tensor im = mean ? sine.mean(0) : weights.matmul(sine);
    ctx->save_for_backward({features, frequencies, weights, cosine, sine});
    return {re, im};
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const at::Tensor& features = saved[0];
    const at::Tensor& frequencies = saved[1];
    const at::Tensor& weights = saved[2];
    const at::Tensor& cosine = saved[3];
    const at::Tensor& sine = saved[4];
    const bool need_features = ctx->needs_input_grad(0);
    const bool need_frequencies = ctx->needs_input_grad(1);
    if (!need_features && !need_frequencies) return {at::Tensor(), at::Tensor(), at::Tensor()};
    const at::Tensor d_re = grads[0].defined() ? grads[0] : at::zeros_like(cosine[0]);
    const at::Tensor d_im = grads[1].defined() ? grads[1] : at::zeros_like(cosine[0]);
    at::Tensor g = cosine * d_im.unsqueeze(0);
    g.addcmul_(sine, d_re.unsqueeze(0), -1.0);
    if (weights.numel() == 0) {
      g.div_(static_cast<double>(cosine.size(0)));
    } else {
      g.mul_(weights.unsqueeze(1));
    }
    return {need_features ? g.matmul(frequencies) : at::Tensor(),
            need_frequencies ? g.t().matmul(features) : at::Tensor(), at::Tensor()};
  }
};

}  // namespace

at::Tensor normalizeFeatures(const at::Tensor& features) {
  return features / features.norm(2, {1}, /*keepdim=*/true).clamp_min(1e-12);
}

CharacteristicFunction characteristicFunction(const at::Tensor& features,
                                              const at::Tensor& frequencies,
                                              const at::Tensor& weights) {
  checkFeatures(features, frequencies);
  at::Tensor w = at::empty({0}, features.options());
  if (weights.defined()) {
    if (weights.dim() != 1 || weights.size(0) != features.size(0)) {
      throw std::invalid_argument("CF: weights must be [n] for features [n, D]");
    }
    w = weights.detach().to(features.scalar_type());
  }
  const at::Tensor t = frequencies.to(features.scalar_type());
  const auto parts = CharacteristicFunctionOp::apply(features, t, w);
  return {parts[0], parts[1]};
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
