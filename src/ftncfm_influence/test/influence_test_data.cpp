#include "influence_test_data.h"

#include <filesystem>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/policy_model.h"
#include "ftncfm_core/toy_dataset.h"

namespace ftncfm::test {

ModelConfig tinyInfluenceModelConfig() {
  ModelConfig config;
  config.image_width = config.image_height = 16;
  config.cnn_channels = {8, 16};
  config.d_model = 16;
  config.heads = 2;
  config.layers = 1;
  config.feedforward = 32;
  config.action_hidden = 16;
  config.max_instruction_tokens = 6;
  return config;
}

Dataset tinyInfluenceDataset(uint64_t seed) {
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

InfluenceFixtureFiles writeInfluenceFixture(const std::string& dir, uint64_t seed) {
  std::filesystem::create_directories(dir);
  const Dataset data = tinyInfluenceDataset(seed);
  InfluenceFixtureFiles files;
  files.dataset_path = dir + "/toy.ftncfmds";
  files.model_path = dir + "/guide.ckpt";
  saveDatasetCache(data, files.dataset_path);
  PolicyModel::forData(tinyInfluenceModelConfig(), data, data.train_indices, seed)
      .save(files.model_path);
  return files;
}

InfluenceJobParams tinyJobParams(const InfluenceFixtureFiles& files) {
  InfluenceJobParams p;
  p.dataset_path = files.dataset_path;
  p.model_path = files.model_path;
  p.chunk_size = 4;
  p.chunks_per_shard = 2;
  p.lissa.depth = 8;
  p.lissa.minibatch_size = 8;
  p.lissa.power_iterations = 5;
  p.lissa.power_batch_size = 16;
  p.lissa.seed = 11;
  return p;
}

}  // namespace ftncfm::test
