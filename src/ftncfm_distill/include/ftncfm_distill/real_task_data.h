// One task's real training samples as distillation sees them. Only the TRAINING split belongs
// here: the validation split never enters the real side (the caller builds this from the data
// set's training episodes).
#pragma once

#include <ATen/core/Tensor.h>

#include <cstdint>
#include <string>
#include <vector>

namespace ftncfm {
namespace distill {

struct RealTaskData {
  int64_t task_index = 0;   // passed to FeatureNetwork::features and carried by synthetic samples
  std::string task;         // task class name (instruction template)
  std::string instruction;  // the task's most frequent phrasing (taskInstruction)

  // N training samples. images [N, 3, H, W], float in [0, 1] or uint8 (0..255, converted per
  // chunk, which keeps a large set's memory at a quarter); states [N, S] and actions [N, A] float.
  at::Tensor images;
  at::Tensor states;
  at::Tensor actions;
  // Sampling probabilities p [N] (docs/algorithm.md, "Weights to sampling probabilities"), >= 0,
  // not all 0; renormalized within the task (the characteristic function is matched per task).
  at::Tensor probabilities;
  // Stable sample ids ("bag/episode/step"), N of them.
  std::vector<std::string> ids;
  // Each row's own instruction, N of them (the recordings phrase a task 3-4 ways), or empty when
  // every row is `instruction`. A synthetic sample started from row i is encoded with row i's
  // phrasing, so its features start at that row's (lab log entries 14 and 16).
  std::vector<std::string> row_instructions;
  // Optional precomputed features h [N, D] of the same frozen network (e.g. stage 1's feature
  // chunks); when undefined the distiller computes them once.
  at::Tensor features;

  int64_t size() const { return static_cast<int64_t>(ids.size()); }
};

// Throws std::invalid_argument naming the task and the field when shapes, types, ranges or
// counts disagree (images outside [0, 1], negative or all-zero p, wrong id count, ...).
void validate(const RealTaskData& data);

}  // namespace distill
}  // namespace ftncfm
