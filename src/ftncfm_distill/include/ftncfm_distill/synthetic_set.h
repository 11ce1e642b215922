// The learnable synthetic samples of one task (the implicit generator of docs/algorithm.md, Stage
// 3): images, states and actions as tensors that the descent step optimizes directly (a minibatch
// of rows at a time, see RowAdamW).
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_distill/distill_params.h"
#include "ftncfm_distill/real_task_data.h"

namespace ftncfm {
namespace distill {

struct SyntheticTask {
  int64_t task_index = 0;  // the task every sample belongs to
  std::string task;
  // The task's most frequent phrasing. A sample started from a real row is encoded and exported
  // with that row's own phrasing instead (syntheticRowInstructions); a Gaussian one is encoded
  // with this and exported with its nearest real sample's.
  std::string instruction;
  at::Tensor images;   // [M, 3, H, W] float in [0, 1] (clamped after every step)
  at::Tensor states;   // [M, S]
  at::Tensor actions;  // [M, A]
  // kRealByP: the real row each sample started from; empty for kGaussian.
  std::vector<int64_t> init_rows;

  int64_t size() const { return images.defined() ? images.size(0) : 0; }
};

// budget samples for one task, as contiguous float32 tensors on device:
// - kRealByP: copies of real rows drawn by p without replacement (with replacement only when the
//   budget exceeds the number of samples with p > 0), so the set starts where p puts its mass;
// - kGaussian: images N(0.5, noise_std) clamped to [0, 1], states and actions N(mean, std) per
//   dimension of the task's real samples.
// All draws use a CPU generator seeded with seed.
SyntheticTask initializeSyntheticTask(const RealTaskData& real, int64_t budget, SyntheticInit init,
                                      double noise_std, uint64_t seed,
                                      const std::string& device = "cpu");

// The instruction each synthetic sample's features are computed with: its init row's own
// phrasing (kRealByP, where the real side has row_instructions), else empty (every sample takes
// the task's instruction). Throws std::invalid_argument on an init row outside the real rows.
std::vector<std::string> syntheticRowInstructions(const SyntheticTask& synthetic,
                                                  const RealTaskData& real);

// Real images as float in [0, 1] (uint8 divided by 255, float as is).
at::Tensor imagesAsFloat(const at::Tensor& images);

}  // namespace distill
}  // namespace ftncfm
