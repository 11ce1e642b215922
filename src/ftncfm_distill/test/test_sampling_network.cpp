// The sampling network psi (docs/algorithm.md, Stage 3): architecture, range, seeded
// initialization, state.
#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include <cmath>

#include "ftncfm_distill/sampling_network.h"

namespace ftncfm {
namespace distill {
namespace {

TEST(SamplingNetwork, LayerNormArchitectureShapesAndRange) {
  SamplingNetwork psi(16, PsiNorm::kLayerNorm, 11);
  EXPECT_EQ(psi.dim(), 16);
  // 3 x (Linear weight, bias; LayerNorm weight, bias), no buffers.
  const auto state = psi.namedState();
  ASSERT_EQ(psi.parameters().size(), 12u);
  ASSERT_EQ(state.size(), 12u);
  const double bound = 1.0 / std::sqrt(16.0);
  for (const auto& [name, tensor] : state) {
    if (tensor.dim() == 2) {
      EXPECT_EQ(tensor.sizes(), (at::IntArrayRef{16, 16})) << name;
      EXPECT_LE(tensor.abs().max().item<double>(), bound) << name;
    }
  }
  const at::Tensor t = psi.frequencies(1024, 1.0, at::detail::createCPUGenerator(3));
  EXPECT_EQ(t.sizes(), (at::IntArrayRef{1024, 16}));
  EXPECT_LE(t.abs().max().item<double>(), 1.0);  // Tanh
  EXPECT_GT(t.std().item<double>(), 0.1);        // not collapsed
  const at::Tensor scaled = psi.frequencies(1024, 2.5, at::detail::createCPUGenerator(3));
  EXPECT_TRUE(at::allclose(scaled, 2.5 * t));
}

TEST(SamplingNetwork, ForwardIsTheStatedComposition) {
  SamplingNetwork psi(4, PsiNorm::kLayerNorm, 5);
  std::vector<at::Tensor> p;
  for (const auto& [name, tensor] : psi.namedState()) p.push_back(tensor.detach());
  const at::Tensor noise = at::randn({7, 4}, at::detail::createCPUGenerator(9), at::kFloat);
  at::Tensor x = noise;
  for (int layer = 0; layer < 3; ++layer) {
    x = at::linear(x, p[4 * layer], p[4 * layer + 1]);
    x = at::layer_norm(x, {4}, p[4 * layer + 2], p[4 * layer + 3], 1e-5);
    x = layer < 2 ? at::leaky_relu(x, 0.2) : at::tanh(x);
  }
  EXPECT_TRUE(at::allclose(psi.forward(noise), x, 1e-5, 1e-6));
}

TEST(SamplingNetwork, BatchNormOptionHasRunningStatistics) {
  SamplingNetwork psi(8, PsiNorm::kBatchNorm, 1);
  EXPECT_EQ(psi.parameters().size(), 12u);
  EXPECT_EQ(psi.namedState().size(), 12u + 3u * 3u);  // running mean, var, count per norm
  const at::Tensor t = psi.frequencies(256, 1.0, at::detail::createCPUGenerator(2));
  EXPECT_EQ(t.sizes(), (at::IntArrayRef{256, 8}));
  EXPECT_LE(t.abs().max().item<double>(), 1.0);
}

TEST(SamplingNetwork, SeededInitAndStateRoundTrip) {
  SamplingNetwork a(6, PsiNorm::kLayerNorm, 42);
  SamplingNetwork b(6, PsiNorm::kLayerNorm, 42);
  SamplingNetwork c(6, PsiNorm::kLayerNorm, 43);
  bool differs = false;
  for (size_t i = 0; i < a.parameters().size(); ++i) {
    EXPECT_TRUE(at::equal(a.parameters()[i], b.parameters()[i]));
    differs = differs || !at::equal(a.parameters()[i], c.parameters()[i]);
  }
  EXPECT_TRUE(differs);
  c.loadState(a.namedState());
  for (size_t i = 0; i < a.parameters().size(); ++i) {
    EXPECT_TRUE(at::equal(a.parameters()[i], c.parameters()[i]));
  }
  SamplingNetwork other(5, PsiNorm::kLayerNorm, 42);
  EXPECT_THROW(other.loadState(a.namedState()), std::runtime_error);
  EXPECT_THROW(a.forward(at::randn({3, 5})), std::invalid_argument);
}

TEST(SamplingNetwork, GradientsReachEveryParameter) {
  SamplingNetwork psi(5, PsiNorm::kLayerNorm, 7);
  psi.frequencies(32, 1.0, at::detail::createCPUGenerator(1)).pow(2).sum().backward();
  for (const at::Tensor& parameter : psi.parameters()) {
    ASSERT_TRUE(parameter.grad().defined());
    EXPECT_GT(parameter.grad().abs().sum().item<double>(), 0.0);
  }
}

}  // namespace
}  // namespace distill
}  // namespace ftncfm
