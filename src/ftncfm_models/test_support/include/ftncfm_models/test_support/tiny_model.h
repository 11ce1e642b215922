// Shared by the model, influence and pipeline tests: a model small enough to train in a fraction
// of a second, toy data sets, and the fixture files (data set cache + fresh checkpoint) that node
// tests hand to the nodes. Header-only, test use only (not installed).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

#include "ftncfm_core/dataset.h"
#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/toy_dataset.h"
#include "ftncfm_models/model_config.h"
#include "ftncfm_models/policy_model.h"

namespace ftncfm::test {

// width: d_model and the action head's width (the feed-forward layer is twice as wide).
inline models::ModelConfig tinyModelConfig(int width = 32) {
  models::ModelConfig config;
  config.image_width = config.image_height = 16;
  config.cnn_channels = {8, 16};  // 16x16 -> an 8x8 keypoint map (4x4 tokens for cnn_patches)
  config.d_model = width;
  config.heads = 2;
  config.layers = 1;
  config.feedforward = 2 * width;
  config.action_hidden = width;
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

// 8 episodes x 6 steps of 16x16 images; episodes alternate between "task_a" and "task_b"; the last
// two episodes (one per task) are the validation split.
inline Dataset tinyTwoTaskDataset(uint64_t seed = 3) {
  ToyDatasetOptions options;
  options.episodes = 8;
  options.steps_per_episode = 6;
  options.validation_episodes = 2;
  options.image_size = 16;
  options.seed = seed;
  Dataset data = makeToyDataset(options);
  for (Sample& s : data.samples) s.task = s.id.episode % 2 == 0 ? "task_a" : "task_b";
  return data;
}

// The width of the fixture's checkpoint (smaller than tinyModelConfig's default: the influence
// tests form its Hessian).
constexpr int kFixtureModelWidth = 16;

struct ModelFixtureFiles {
  std::string dataset_path;
  std::string model_path;
};

// Writes <dir>/toy.ftncfmds (tinyTwoTaskDataset) and <dir>/guide.ckpt (a freshly initialized
// tinyModelConfig(kFixtureModelWidth) policy), creating dir.
inline ModelFixtureFiles writeModelFixture(const std::string& dir, uint64_t seed = 3) {
  std::filesystem::create_directories(dir);
  const Dataset data = tinyTwoTaskDataset(seed);
  ModelFixtureFiles files;
  files.dataset_path = dir + "/toy.ftncfmds";
  files.model_path = dir + "/guide.ckpt";
  saveDatasetCache(data, files.dataset_path);
  models::PolicyModel::forData(tinyModelConfig(kFixtureModelWidth), data, data.train_indices, seed)
      .save(files.model_path);
  return files;
}

}  // namespace ftncfm::test
