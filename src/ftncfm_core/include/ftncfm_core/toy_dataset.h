// A small synthetic data set for tests and benches: colored squares on a gray table, a gripper
// (white dot) whose position is the state, and the instruction "push the <color> block". The
// action is the step from the gripper toward the named block, so a policy must ground the
// color word in the image.
#pragma once

#include <cstdint>

#include "ftncfm_core/dataset.h"

namespace ftncfm {

struct ToyDatasetOptions {
  int episodes = 8;
  int steps_per_episode = 8;
  int image_size = 32;          // square images
  int objects = 3;              // distinct colors per scene, at most 4
  int validation_episodes = 2;  // the last episodes
  uint64_t seed = 1;
};

Dataset makeToyDataset(const ToyDatasetOptions& options);

}  // namespace ftncfm
