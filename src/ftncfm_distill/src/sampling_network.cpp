#include "ftncfm_distill/sampling_network.h"

#include <ATen/CPUGeneratorImpl.h>
#include <torch/nn/module.h>
#include <torch/nn/modules/activation.h>
#include <torch/nn/modules/batchnorm.h>
#include <torch/nn/modules/container/sequential.h>
#include <torch/nn/modules/linear.h>
#include <torch/nn/modules/normalization.h>

#include <cmath>
#include <map>
#include <stdexcept>

namespace ftncfm {
namespace distill {

struct SamplingNetwork::Impl {
  int64_t dim = 0;
  torch::nn::Sequential net;
};

SamplingNetwork::SamplingNetwork(int64_t dim, PsiNorm norm, uint64_t init_seed,
                                 const std::string& device)
    : impl_(std::make_unique<Impl>()) {
  if (dim <= 0) throw std::invalid_argument("SamplingNetwork: dim must be positive");
  impl_->dim = dim;
  at::Generator generator = at::detail::createCPUGenerator(init_seed);
  const double bound = 1.0 / std::sqrt(static_cast<double>(dim));
  for (int layer = 0; layer < 3; ++layer) {
    torch::nn::Linear linear(dim, dim);
    {
      torch::NoGradGuard no_grad;
      linear->weight.uniform_(-bound, bound, generator);
      linear->bias.uniform_(-bound, bound, generator);
    }
    impl_->net->push_back(linear);
    if (norm == PsiNorm::kLayerNorm) {
      impl_->net->push_back(torch::nn::LayerNorm(torch::nn::LayerNormOptions({dim})));
    } else {
      impl_->net->push_back(torch::nn::BatchNorm1d(dim));
    }
    if (layer < 2) {
      impl_->net->push_back(
          torch::nn::LeakyReLU(torch::nn::LeakyReLUOptions().negative_slope(0.2)));
    } else {
      impl_->net->push_back(torch::nn::Tanh());
    }
  }
  impl_->net->to(at::Device(device));
  impl_->net->train();
}

SamplingNetwork::~SamplingNetwork() = default;
SamplingNetwork::SamplingNetwork(SamplingNetwork&&) noexcept = default;
SamplingNetwork& SamplingNetwork::operator=(SamplingNetwork&&) noexcept = default;

int64_t SamplingNetwork::dim() const { return impl_->dim; }

at::Tensor SamplingNetwork::forward(const at::Tensor& noise) {
  if (noise.dim() != 2 || noise.size(1) != impl_->dim) {
    throw std::invalid_argument("SamplingNetwork: noise must be [K, " + std::to_string(impl_->dim) +
                                "]");
  }
  return impl_->net->forward(noise);
}

at::Tensor SamplingNetwork::frequencies(int64_t count, double scale, at::Generator generator) {
  const at::Tensor noise = at::randn({count, impl_->dim}, generator, at::TensorOptions(at::kFloat));
  const at::Tensor psi = forward(noise.to(impl_->net->parameters().front().device()));
  return scale == 1.0 ? psi : psi * scale;
}

std::vector<at::Tensor> SamplingNetwork::parameters() const { return impl_->net->parameters(); }

std::vector<std::pair<std::string, at::Tensor>> SamplingNetwork::namedState() const {
  std::vector<std::pair<std::string, at::Tensor>> state;
  for (const auto& item : impl_->net->named_parameters())
    state.emplace_back(item.key(), item.value());
  for (const auto& item : impl_->net->named_buffers()) state.emplace_back(item.key(), item.value());
  return state;
}

void SamplingNetwork::loadState(const std::vector<std::pair<std::string, at::Tensor>>& state) {
  std::map<std::string, at::Tensor> given(state.begin(), state.end());
  torch::NoGradGuard no_grad;
  for (auto& [name, tensor] : namedState()) {
    const auto found = given.find(name);
    if (found == given.end()) throw std::runtime_error("psi state lacks '" + name + "'");
    if (found->second.sizes() != tensor.sizes() || found->second.dtype() != tensor.dtype()) {
      throw std::runtime_error("psi state '" + name + "' has the wrong shape or type");
    }
    tensor.copy_(found->second);
  }
}

}  // namespace distill
}  // namespace ftncfm
