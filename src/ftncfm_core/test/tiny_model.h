// Shared by the model tests: a model small enough to train in a fraction of a second.
#pragma once

#include "ftncfm_core/model_config.h"
#include "ftncfm_core/toy_dataset.h"

namespace ftncfm {

inline ModelConfig tinyModelConfig() {
  ModelConfig config;
  config.image_width = config.image_height = 16;
  config.cnn_channels = {8, 16};  // 16x16 -> an 8x8 keypoint map (4x4 tokens for cnn_patches)
  config.d_model = 32;
  config.heads = 2;
  config.layers = 1;
  config.feedforward = 64;
  config.action_hidden = 32;
  config.max_instruction_tokens = 6;
  return config;
}

inline Dataset tinyDataset(int episodes, int steps, int validation_episodes, uint64_t seed = 1) {
  ToyDatasetOptions options;
  options.episodes = episodes;
  options.steps_per_episode = steps;
  options.validation_episodes = validation_episodes;
  options.image_size = 16;
  options.seed = seed;
  return makeToyDataset(options);
}

}  // namespace ftncfm
