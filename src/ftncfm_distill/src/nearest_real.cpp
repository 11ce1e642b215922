#include "ftncfm_distill/nearest_real.h"

#include <ATen/ATen.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace ftncfm {
namespace distill {

NearestReal nearestReal(const at::Tensor& synthetic, const at::Tensor& real, int64_t chunk) {
  if (synthetic.dim() != 2 || real.dim() != 2 || synthetic.size(1) != real.size(1)) {
    throw std::invalid_argument("nearestReal: features must be [M, D] and [N, D]");
  }
  if (real.size(0) == 0) throw std::invalid_argument("nearestReal: no real features");
  if (chunk <= 0) throw std::invalid_argument("nearestReal: chunk must be positive");
  const int64_t m = synthetic.size(0);
  const at::Tensor s = synthetic.detach().to(at::kDouble);
  const at::Tensor s_norm = (s * s).sum(1, /*keepdim=*/true);  // [M, 1]
  at::Tensor best = at::full({m}, std::numeric_limits<double>::infinity(), s.options());
  at::Tensor best_row = at::zeros({m}, s.options().dtype(at::kLong));
  for (int64_t start = 0; start < real.size(0); start += chunk) {
    const int64_t length = std::min(chunk, real.size(0) - start);
    const at::Tensor r = real.detach().narrow(0, start, length).to(s.device(), at::kDouble);
    const at::Tensor squared =
        (s_norm + (r * r).sum(1).unsqueeze(0) - 2.0 * s.matmul(r.t())).clamp_min(0.0);  // [M, L]
    const auto [value, index] = squared.min(1);
    const at::Tensor better = value < best;
    best = at::where(better, value, best);
    best_row = at::where(better, index + start, best_row);
  }
  const at::Tensor rows = best_row.cpu().contiguous();
  const at::Tensor distances = best.sqrt().cpu().contiguous();
  NearestReal result;
  result.rows.assign(rows.data_ptr<int64_t>(), rows.data_ptr<int64_t>() + m);
  result.distances.assign(distances.data_ptr<double>(), distances.data_ptr<double>() + m);
  return result;
}

}  // namespace distill
}  // namespace ftncfm
