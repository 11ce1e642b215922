// What test/train_node_test.yaml plus a goal's seed and budget configure, built without the
// node's code: the in-process training a train_node test compares the node's weights with.
// Header-only, test use only (not installed).
#pragma once

#include <cstdint>

#include "ftncfm_models/test_support/tiny_model.h"
#include "ftncfm_models/training.h"

namespace ftncfm::test {

inline models::TrainingConfig trainNodeReferenceConfig(int64_t budget_steps, uint64_t seed) {
  models::TrainingConfig config;
  config.model = tinyModelConfig(kFixtureModelWidth);
  config.batch_size = 16;
  config.eval_every = 10;
  config.log_every = 5;
  config.threads = 1;
  config.seed = seed;
  config.budget_steps = budget_steps;
  config.print_progress = false;
  return config;
}

}  // namespace ftncfm::test
