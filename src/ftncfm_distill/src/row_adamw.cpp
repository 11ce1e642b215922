#include "ftncfm_distill/row_adamw.h"

#include <ATen/ATen.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace ftncfm {
namespace distill {

RowAdamW::RowAdamW(at::Tensor param)
    : param_(std::move(param)),
      exp_avg_(at::zeros_like(param_, at::MemoryFormat::Contiguous)),
      exp_avg_sq_(at::zeros_like(param_, at::MemoryFormat::Contiguous)),
      steps_(at::zeros({param_.size(0)}, at::TensorOptions(at::kLong))) {
  if (param_.dim() < 1) throw std::invalid_argument("RowAdamW: param needs a row dimension");
}

void RowAdamW::step(const at::Tensor& rows, const at::Tensor& grad,
                    const RowAdamWOptions& options) {
  if (rows.dim() != 1 || grad.dim() != param_.dim() || grad.size(0) != rows.size(0)) {
    throw std::invalid_argument("RowAdamW: rows [B] and grad [B, ...] must agree with param");
  }
  at::NoGradGuard no_grad;
  const int64_t batch = rows.size(0);
  const at::Tensor cpu_rows = rows.to(at::kCPU, at::kLong).contiguous();
  const int64_t* row = cpu_rows.data_ptr<int64_t>();
  int64_t* steps = steps_.data_ptr<int64_t>();
  // Per-row step size and sqrt(bias correction 2), in double on the CPU like torch's scalars.
  std::vector<double> step_size(batch);
  std::vector<double> bias2_sqrt(batch);
  for (int64_t b = 0; b < batch; ++b) {
    const double s = static_cast<double>(++steps[row[b]]);
    step_size[b] = -options.lr / (1.0 - std::pow(options.beta1, s));
    bias2_sqrt[b] = std::sqrt(1.0 - std::pow(options.beta2, s));
  }
  std::vector<int64_t> shape(param_.dim(), 1);
  shape[0] = batch;
  const auto as_rows = [&](const std::vector<double>& values) {
    return at::tensor(values, at::kDouble).to(param_.scalar_type()).view(shape).to(param_.device());
  };
  const at::Tensor device_rows = cpu_rows.to(param_.device());
  at::Tensor p = param_.index_select(0, device_rows);
  at::Tensor m = exp_avg_.index_select(0, device_rows);
  at::Tensor v = exp_avg_sq_.index_select(0, device_rows);
  const at::Tensor g = grad.to(param_.scalar_type());
  if (options.weight_decay != 0.0) p.mul_(1.0 - options.lr * options.weight_decay);
  m.mul_(options.beta1).add_(g, 1.0 - options.beta1);
  v.mul_(options.beta2).addcmul_(g, g, 1.0 - options.beta2);
  const at::Tensor denom = (v.sqrt() / as_rows(bias2_sqrt)).add_(options.eps);
  // torch's p.addcdiv_(m, denom, -step_size) evaluates p + (value * m) / denom per element.
  if (options.lr_scale.defined()) {
    if (options.lr_scale.sizes() != param_.sizes().slice(1)) {
      throw std::invalid_argument("RowAdamW: lr_scale must have the shape of one row");
    }
    p.addcdiv_(m * as_rows(step_size) * options.lr_scale.to(param_.options()), denom);
  } else {
    p.addcdiv_(m * as_rows(step_size), denom);
  }
  if (std::isfinite(options.clamp_min) || std::isfinite(options.clamp_max)) {
    p.clamp_(options.clamp_min, options.clamp_max);
  }
  param_.index_copy_(0, device_rows, p);
  exp_avg_.index_copy_(0, device_rows, m);
  exp_avg_sq_.index_copy_(0, device_rows, v);
}

}  // namespace distill
}  // namespace ftncfm
