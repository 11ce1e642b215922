// AdamW on the rows of a tensor that a minibatch touched. Each row (one synthetic sample) is its
// own parameter with its own moments and step count, stepped only when it is in the minibatch, so
// a descent step costs O(minibatch), not O(synthetic set): the per-iteration cost does not grow
// with the ratio, and rows outside the minibatch do not drift on stale momentum. With every row
// in every minibatch it is exactly torch's AdamW (bitwise, a test checks it).
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <limits>

namespace ftncfm {
namespace distill {

struct RowAdamWOptions {
  double lr = 0.01;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double eps = 1e-8;
  double weight_decay = 0.0;
  // Optional per-element factor of the step, shaped like one row (e.g. [S]): the step of element
  // j is lr * lr_scale[j] * ... (a state dimension moves in units of its own spread). Undefined:
  // 1 everywhere. Weight decay keeps the plain lr.
  at::Tensor lr_scale;
  // After the step the updated rows are clamped to [clamp_min, clamp_max] (pixels: [0, 1]).
  double clamp_min = -std::numeric_limits<double>::infinity();
  double clamp_max = std::numeric_limits<double>::infinity();
};

class RowAdamW {
 public:
  // param [M, ...] is updated in place (it needs no requires_grad).
  explicit RowAdamW(at::Tensor param);

  // rows [B] distinct row indices (int64, any device), grad [B, ...] the loss gradient of those
  // rows in that order. As torch's AdamW per row r: p *= 1 - lr wd; m = b1 m + (1 - b1) g;
  // v = b2 v + (1 - b2) g^2; p -= lr / (1 - b1^s_r) * m / (sqrt(v) / sqrt(1 - b2^s_r) + eps).
  void step(const at::Tensor& rows, const at::Tensor& grad, const RowAdamWOptions& options);

  const at::Tensor& param() const { return param_; }
  // The state, for checkpoints (restore by copy_ into these): moments like param, step counts
  // int64 [M] on the CPU.
  const at::Tensor& expAvg() const { return exp_avg_; }
  const at::Tensor& expAvgSq() const { return exp_avg_sq_; }
  const at::Tensor& steps() const { return steps_; }

 private:
  at::Tensor param_;
  at::Tensor exp_avg_;
  at::Tensor exp_avg_sq_;
  at::Tensor steps_;
};

}  // namespace distill
}  // namespace ftncfm
