// The row-wise AdamW of the descent step: torch's AdamW when every row is in every minibatch,
// per-row step counts otherwise, rows outside the minibatch untouched, the clamp.
#include <ATen/ATen.h>
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>
#include <torch/optim/adamw.h>

#include "ftncfm_distill/row_adamw.h"

namespace ftncfm {
namespace distill {
namespace {

TEST(RowAdamW, EveryRowEveryStepIsTorchAdamWBitwise) {
  at::Generator g = at::detail::createCPUGenerator(1);
  const at::Tensor start = at::randn({6, 2, 3}, g);
  for (double weight_decay : {0.0, 0.01}) {
    at::Tensor reference = start.clone().requires_grad_(true);
    torch::optim::AdamW adamw(
        {reference},
        torch::optim::AdamWOptions(0.05).betas({0.9, 0.99}).weight_decay(weight_decay));
    RowAdamW rows_adamw(start.clone());
    RowAdamWOptions options;
    options.lr = 0.05;
    options.beta2 = 0.99;
    options.weight_decay = weight_decay;
    for (int step = 0; step < 12; ++step) {
      const at::Tensor grad = at::randn({6, 2, 3}, g) * (step % 3 == 0 ? 1e-6 : 1.0);
      reference.mutable_grad() = grad.clone();
      adamw.step();
      // Rows in a different order every step, their gradients in that order.
      const at::Tensor order = at::randperm(6, g, at::kLong);
      rows_adamw.step(order, grad.index_select(0, order), options);
      ASSERT_TRUE(at::equal(rows_adamw.param(), reference.detach()))
          << "step " << step << " weight decay " << weight_decay;
    }
  }
}

TEST(RowAdamW, OnlyTheMinibatchRowsMoveEachWithItsOwnStepCount) {
  at::Generator g = at::detail::createCPUGenerator(2);
  const at::Tensor start = at::randn({4, 5}, g);
  RowAdamW optimizer(start.clone());
  RowAdamWOptions options;
  options.lr = 0.1;
  const at::Tensor g1 = at::randn({2, 5}, g);
  const at::Tensor g2 = at::randn({1, 5}, g);
  optimizer.step(at::tensor({0, 2}, at::kLong), g1, options);
  optimizer.step(at::tensor({2}, at::kLong), g2, options);
  EXPECT_TRUE(at::equal(optimizer.param()[1], start[1]));
  EXPECT_TRUE(at::equal(optimizer.param()[3], start[3]));
  EXPECT_EQ(optimizer.steps()[0].item<int64_t>(), 1);
  EXPECT_EQ(optimizer.steps()[1].item<int64_t>(), 0);
  EXPECT_EQ(optimizer.steps()[2].item<int64_t>(), 2);

  // Row 0 took one AdamW step; row 2 two; each equals a one-row AdamW fed only its gradients.
  for (const auto& [row, grads] : {std::pair{int64_t{0}, std::vector<at::Tensor>{g1[0]}},
                                   std::pair{int64_t{2}, std::vector<at::Tensor>{g1[1], g2[0]}}}) {
    at::Tensor single = start[row].clone().requires_grad_(true);
    torch::optim::AdamW adamw({single}, torch::optim::AdamWOptions(0.1).weight_decay(0.0));
    for (const at::Tensor& grad : grads) {
      single.mutable_grad() = grad.clone();
      adamw.step();
    }
    EXPECT_TRUE(at::equal(optimizer.param()[row], single.detach())) << "row " << row;
  }
}

TEST(RowAdamW, ClampsTheUpdatedRowsAndRejectsBadShapes) {
  RowAdamW optimizer(at::full({3, 4}, 0.99));
  RowAdamWOptions options;
  options.lr = 0.5;
  options.clamp_min = 0.0;
  options.clamp_max = 1.0;
  optimizer.step(at::tensor({1}, at::kLong), at::full({1, 4}, -1.0), options);  // pushes up
  EXPECT_EQ(optimizer.param()[1].max().item<double>(), 1.0);
  EXPECT_FLOAT_EQ(optimizer.param()[0].max().item<float>(), 0.99f);
  EXPECT_THROW(optimizer.step(at::tensor({1}, at::kLong), at::zeros({2, 4}), options),
               std::invalid_argument);
  EXPECT_THROW(optimizer.step(at::tensor({1}, at::kLong), at::zeros({1, 4, 1}), options),
               std::invalid_argument);
}

TEST(RowAdamW, LrScaleScalesEachElementsStep) {
  at::Generator g = at::detail::createCPUGenerator(3);
  const at::Tensor start = at::randn({4, 2}, g);
  RowAdamW plain(start.clone());
  RowAdamW scaled(start.clone());
  const at::Tensor rows = at::arange(4, at::kLong);
  RowAdamWOptions options;
  options.lr = 0.1;
  RowAdamWOptions with_scale = options;
  with_scale.lr_scale = at::tensor({1.0f, 0.25f});
  for (int step = 0; step < 3; ++step) {
    const at::Tensor grad = at::randn({4, 2}, g);
    plain.step(rows, grad, options);
    scaled.step(rows, grad, with_scale);
  }
  const at::Tensor moved_plain = plain.param() - start;
  const at::Tensor moved_scaled = scaled.param() - start;
  EXPECT_TRUE(at::allclose(moved_scaled.select(1, 0), moved_plain.select(1, 0), 0, 1e-6));
  EXPECT_TRUE(at::allclose(moved_scaled.select(1, 1), moved_plain.select(1, 1) * 0.25, 1e-5, 1e-6));
  with_scale.lr_scale = at::ones({3});
  EXPECT_THROW(scaled.step(rows, at::zeros({4, 2}), with_scale), std::invalid_argument);
}

}  // namespace
}  // namespace distill
}  // namespace ftncfm
