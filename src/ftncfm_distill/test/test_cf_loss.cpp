// The characteristic-function loss (docs/algorithm.md, Stage 3; issue 12 "Loss tests").
#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <vector>

#include "ftncfm_distill/cf_loss.h"

namespace ftncfm {
namespace distill {
namespace {

using Complex = std::complex<double>;

at::Generator generator(uint64_t seed) { return at::detail::createCPUGenerator(seed); }

at::Tensor matrix(const std::vector<std::vector<double>>& rows) {
  at::Tensor result = at::empty(
      {static_cast<int64_t>(rows.size()), static_cast<int64_t>(rows[0].size())}, at::kDouble);
  for (size_t i = 0; i < rows.size(); ++i) {
    for (size_t j = 0; j < rows[i].size(); ++j) result[i][j] = rows[i][j];
  }
  return result;
}

std::vector<double> unit(std::vector<double> v) {
  double norm = 0.0;
  for (double x : v) norm += x * x;
  norm = std::sqrt(norm);
  for (double& x : v) x /= norm;
  return v;
}

double dot(const std::vector<double>& a, const std::vector<double>& b) {
  double result = 0.0;
  for (size_t i = 0; i < a.size(); ++i) result += a[i] * b[i];
  return result;
}

TEST(CfLoss, EqualsExplicitComplexArithmeticOnATinyCase) {
  // Two real samples with p = (0.2, 0.6) (renormalized to 0.25, 0.75), two synthetic samples,
  // three frequencies; the features are not unit length (the loss normalizes them).
  const std::vector<std::vector<double>> real = {{3.0, 0.0}, {1.0, 2.0}};
  const std::vector<double> p = {0.2, 0.6};
  const std::vector<std::vector<double>> synthetic = {{0.6, 0.8}, {-1.0, 0.5}};
  const std::vector<std::vector<double>> t = {{1.0, 2.0}, {-0.5, 0.3}, {2.5, -1.5}};
  const double alpha = 0.5;
  const double beta = 0.5;

  double expected = 0.0;
  for (const auto& frequency : t) {
    Complex cf_real = 0.0;
    for (size_t i = 0; i < real.size(); ++i) {
      cf_real += p[i] / (p[0] + p[1]) * std::exp(Complex(0.0, dot(frequency, unit(real[i]))));
    }
    Complex cf_synthetic = 0.0;
    for (const auto& s : synthetic) {
      cf_synthetic += 0.5 * std::exp(Complex(0.0, dot(frequency, unit(s))));
    }
    const double amp = std::pow(std::abs(cf_real) - std::abs(cf_synthetic), 2);
    const double pha = std::max(
        2.0 * (std::abs(cf_real) * std::abs(cf_synthetic) - cf_real.real() * cf_synthetic.real() -
               cf_real.imag() * cf_synthetic.imag()),
        1e-12);
    expected += std::sqrt(alpha * amp + beta * pha) / static_cast<double>(t.size());
  }

  const at::Tensor p_tensor = at::tensor(p, at::kDouble);
  const double loss =
      weightedCfLoss(matrix(real), p_tensor, matrix(synthetic), matrix(t)).item<double>();
  EXPECT_NEAR(loss, expected, 1e-12);
  const double loss_float =
      weightedCfLoss(matrix(real).to(at::kFloat), p_tensor.to(at::kFloat),
                     matrix(synthetic).to(at::kFloat), matrix(t).to(at::kFloat))
          .item<double>();
  EXPECT_NEAR(loss_float, expected, 1e-6);
  EXPECT_GT(expected, 0.05);  // a case far from zero
}

TEST(CfLoss, AmplitudePlusPhaseIsTheSquaredDistanceOfTheCharacteristicFunctions) {
  at::Generator g = generator(1);
  const at::Tensor real = normalizeFeatures(at::randn({40, 6}, g, at::kDouble));
  const at::Tensor synthetic = normalizeFeatures(at::randn({9, 6}, g, at::kDouble));
  const at::Tensor t = 3.0 * at::randn({32, 6}, g, at::kDouble);
  const at::Tensor p = normalizeProbabilities(at::rand({40}, g, at::kDouble));
  const CharacteristicFunction cf_real = characteristicFunction(real, t, p);
  const CharacteristicFunction cf_synthetic = characteristicFunction(synthetic, t);
  const CfTerms terms = cfTerms(cf_real, cf_synthetic);
  const at::Tensor distance =
      (cf_real.re - cf_synthetic.re).pow(2) + (cf_real.im - cf_synthetic.im).pow(2);
  ASSERT_EQ(terms.amp.size(0), 32);
  for (int64_t k = 0; k < 32; ++k) {
    EXPECT_NEAR((terms.amp[k] + terms.pha[k]).item<double>(), distance[k].item<double>(), 1e-12);
    EXPECT_GE(terms.amp[k].item<double>(), 0.0);
    EXPECT_GE(terms.pha[k].item<double>(), -1e-12);  // >= 0 by Cauchy-Schwarz, up to round-off
  }
}

TEST(CfLoss, ZeroWhenBothSidesAreTheSameSet) {
  at::Generator g = generator(2);
  const at::Tensor features = at::randn({12, 5}, g, at::kDouble);
  const at::Tensor t = at::randn({64, 5}, g, at::kDouble);
  const at::Tensor shuffled = features.index_select(0, at::randperm(12, g, at::kLong));
  const CharacteristicFunction a = characteristicFunction(normalizeFeatures(features), t);
  const CharacteristicFunction b = characteristicFunction(normalizeFeatures(shuffled), t);
  const CfTerms terms = cfTerms(a, b);
  EXPECT_LT(terms.amp.abs().max().item<double>(), 1e-12);
  EXPECT_LT(terms.pha.abs().max().item<double>(), 1e-12);
  // What is left is the clamp: sqrt(beta * 1e-12) per frequency.
  const double floor = std::sqrt(0.5 * 1e-12);
  EXPECT_NEAR(plainCfLoss(features, shuffled, t).item<double>(), floor, 1e-9);
  // Weighted with uniform p, and in float32.
  EXPECT_NEAR(weightedCfLoss(features, at::ones({12}, at::kDouble), shuffled, t).item<double>(),
              floor, 1e-9);
  EXPECT_LT(plainCfLoss(features.to(at::kFloat), shuffled.to(at::kFloat), t.to(at::kFloat))
                .item<double>(),
            1e-3);
  // The phase clamp is what keeps the gradient finite at equality.
  const at::Tensor leaf = shuffled.clone().requires_grad_(true);
  plainCfLoss(features, leaf, t).backward();
  EXPECT_TRUE(leaf.grad().isfinite().all().item<bool>());
}

TEST(CfLoss, UniformWeightsGivePlainNcfm) {
  at::Generator g = generator(3);
  const at::Tensor real = at::randn({30, 8}, g, at::kDouble);
  const at::Tensor synthetic = at::randn({5, 8}, g, at::kDouble);
  const at::Tensor t = at::randn({128, 8}, g, at::kDouble);
  const double plain = plainCfLoss(real, synthetic, t).item<double>();
  for (double constant : {1.0, 1.0 / 30.0, 7.5}) {
    EXPECT_NEAR(
        weightedCfLoss(real, at::full({30}, constant, at::kDouble), synthetic, t).item<double>(),
        plain, 1e-12);
  }
  EXPECT_NEAR(weightedCfLoss(real.to(at::kFloat), at::ones({30}), synthetic.to(at::kFloat),
                             t.to(at::kFloat))
                  .item<double>(),
              plain, 1e-6);
  // And non-uniform weights change the loss.
  at::Tensor skewed = at::ones({30}, at::kDouble);
  skewed.narrow(0, 0, 10).fill_(20.0);
  EXPECT_GT(std::abs(weightedCfLoss(real, skewed, synthetic, t).item<double>() - plain), 1e-3);
}

TEST(CfLoss, WeightedAverageAndSampledMinibatchesAgreeInExpectation) {
  at::Generator g = generator(4);
  const int64_t n = 50;
  const at::Tensor real = normalizeFeatures(at::randn({n, 4}, g, at::kDouble));
  at::Tensor p = at::rand({n}, g, at::kDouble).pow(3);  // skewed
  p = normalizeProbabilities(p);
  const at::Tensor t = 2.0 * at::randn({8, 4}, g, at::kDouble);
  const CharacteristicFunction weighted = characteristicFunction(real, t, p);

  // The sampled CF is an unbiased estimate of the weighted one: average 400 batches of 64.
  at::Generator draws = generator(5);
  at::Tensor re_sum = at::zeros({8}, at::kDouble);
  at::Tensor im_sum = at::zeros({8}, at::kDouble);
  const int batches = 400;
  for (int b = 0; b < batches; ++b) {
    const at::Tensor rows = sampleByProbability(p, 64, draws);
    const CharacteristicFunction sampled = characteristicFunction(real.index_select(0, rows), t);
    re_sum += sampled.re;
    im_sum += sampled.im;
  }
  // Standard error of a mean of 25,600 values in [-1, 1] is < 0.007.
  EXPECT_LT((re_sum / batches - weighted.re).abs().max().item<double>(), 0.025);
  EXPECT_LT((im_sum / batches - weighted.im).abs().max().item<double>(), 0.025);

  // The draws follow p.
  const at::Tensor rows = sampleByProbability(p, 200000, generator(6));
  const at::Tensor frequency = at::bincount(rows, {}, n).to(at::kDouble) / 200000.0;
  EXPECT_LT((frequency - p).abs().max().item<double>(), 0.006);

  // And so do the losses: a large sampled batch gives the weighted loss.
  const at::Tensor synthetic = at::randn({6, 4}, g, at::kDouble);
  const double exact = weightedCfLoss(real, p, synthetic, t).item<double>();
  const double sampled = sampledCfLoss(real, p, synthetic, t, 100000, generator(7)).item<double>();
  EXPECT_NEAR(sampled, exact, 0.01 * std::max(1.0, exact));
}

TEST(CfLoss, GradientsMatchFiniteDifferences) {
  // The characteristic function has a hand-written backward: check it in every input, on the
  // weighted (real) and the plain (synthetic) side.
  at::Generator g = generator(8);
  const at::Tensor real = at::randn({10, 3}, g, at::kDouble).requires_grad_(true);
  const at::Tensor p = at::rand({10}, g, at::kDouble) + 0.1;
  const at::Tensor synthetic = at::randn({4, 3}, g, at::kDouble).requires_grad_(true);
  const at::Tensor t = at::randn({16, 3}, g, at::kDouble).requires_grad_(true);
  weightedCfLoss(real, p, synthetic, t).backward();
  const std::vector<at::Tensor> leaves = {real, synthetic, t};
  const double h = 1e-6;
  for (size_t which = 0; which < leaves.size(); ++which) {
    const at::Tensor& leaf = leaves[which];
    const at::Tensor flat = leaf.detach().flatten();
    for (int64_t index : {int64_t{0}, int64_t{5}, leaf.numel() - 1}) {
      auto lossAt = [&](double delta) {
        std::vector<at::Tensor> values = {real.detach(), synthetic.detach(), t.detach()};
        at::Tensor moved = flat.clone();
        moved[index] += delta;
        values[which] = moved.view(leaf.sizes());
        return weightedCfLoss(values[0], p, values[1], values[2]).item<double>();
      };
      const double numeric = (lossAt(h) - lossAt(-h)) / (2 * h);
      EXPECT_NEAR(leaf.grad().flatten()[index].item<double>(), numeric, 1e-6)
          << "input " << which << " element " << index;
    }
  }
  // Only the weighted side needs no gradient in the loop: none is made for inputs without one.
  const at::Tensor constant = at::randn({10, 3}, g, at::kDouble);
  const at::Tensor t2 = at::randn({16, 3}, g, at::kDouble).requires_grad_(true);
  const CharacteristicFunction cf = characteristicFunction(constant, t2, normalizeProbabilities(p));
  (cf.re.sum() + 2.0 * cf.im.sum()).backward();
  ASSERT_TRUE(t2.grad().defined());
  // d/dt_k of sum_k (Re_k + 2 Im_k) = sum_i p_i (2 cos - sin)(t_k^T h_i) h_i
  const at::Tensor w = normalizeProbabilities(p);
  const at::Tensor projection = constant.matmul(t2.detach().t());
  const at::Tensor expected =
      ((2.0 * projection.cos() - projection.sin()) * w.unsqueeze(1)).t().matmul(constant);
  EXPECT_TRUE(at::allclose(t2.grad(), expected, 1e-12, 1e-12));
}

TEST(CfLoss, RejectsBadInputs) {
  const at::Tensor a = at::randn({3, 4});
  EXPECT_THROW(characteristicFunction(a, at::randn({2, 5})), std::invalid_argument);
  EXPECT_THROW(characteristicFunction(a, at::randn({2, 4}), at::ones({2})), std::invalid_argument);
  EXPECT_THROW(normalizeProbabilities(at::zeros({3})), std::invalid_argument);
  EXPECT_THROW(normalizeProbabilities(at::tensor({0.5, -0.1, 0.6})), std::invalid_argument);
}

}  // namespace
}  // namespace distill
}  // namespace ftncfm
