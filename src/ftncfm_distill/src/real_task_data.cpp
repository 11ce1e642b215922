#include "ftncfm_distill/real_task_data.h"

#include <ATen/ATen.h>

#include <stdexcept>

namespace ftncfm {
namespace distill {

void validate(const RealTaskData& data) {
  const std::string where =
      "real data of task " + std::to_string(data.task_index) + " ('" + data.task + "'): ";
  auto fail = [&](const std::string& what) { throw std::invalid_argument(where + what); };
  const int64_t n = data.size();
  if (n == 0) fail("no samples");
  if (!data.images.defined() || data.images.dim() != 4 || data.images.size(1) != 3) {
    fail("images must be [N, 3, H, W]");
  }
  if (data.images.size(0) != n) fail("images and ids disagree on N");
  if (data.images.scalar_type() != at::kByte) {
    if (!data.images.is_floating_point()) fail("images must be float in [0, 1] or uint8");
    if (data.images.min().item<double>() < 0.0 || data.images.max().item<double>() > 1.0) {
      fail("float images must lie in [0, 1]");
    }
  }
  for (const auto& [tensor, name] :
       {std::pair{&data.states, "states"}, std::pair{&data.actions, "actions"}}) {
    if (!tensor->defined() || tensor->dim() != 2 || tensor->size(0) != n) {
      fail(std::string(name) + " must be [N, ?] with N = " + std::to_string(n));
    }
    if (!tensor->is_floating_point()) fail(std::string(name) + " must be floating point");
  }
  if (!data.probabilities.defined() || data.probabilities.dim() != 1 ||
      data.probabilities.size(0) != n) {
    fail("probabilities must be [N]");
  }
  if (!data.probabilities.isfinite().all().item<bool>()) fail("probabilities must be finite");
  if (data.probabilities.lt(0).any().item<bool>()) fail("probabilities must be >= 0");
  if (!(data.probabilities.sum().item<double>() > 0.0)) fail("probabilities sum to 0");
  if (!data.row_instructions.empty() && static_cast<int64_t>(data.row_instructions.size()) != n) {
    fail("row_instructions must be empty or one per sample (" +
         std::to_string(data.row_instructions.size()) + " for " + std::to_string(n) + ")");
  }
  if (data.features.defined() && (data.features.dim() != 2 || data.features.size(0) != n)) {
    fail("precomputed features must be [N, D]");
  }
}

}  // namespace distill
}  // namespace ftncfm
