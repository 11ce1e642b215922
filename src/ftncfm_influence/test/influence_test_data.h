// Small data the influence tests make themselves: a toy data set with two tasks (each with its own
// validation episode) saved as a data set cache, and a freshly initialized tiny policy checkpoint.
#pragma once

#include <string>

#include "ftncfm_core/dataset.h"
#include "ftncfm_core/model_config.h"
#include "ftncfm_influence/influence_job.h"

namespace ftncfm::test {

ModelConfig tinyInfluenceModelConfig();
// 8 episodes x 6 steps of 16x16 images; episodes alternate between "task_a" and "task_b"; the last
// two episodes (one per task) are the validation split.
Dataset tinyInfluenceDataset(uint64_t seed = 3);

struct InfluenceFixtureFiles {
  std::string dataset_path;
  std::string model_path;
};
// Writes <dir>/toy.ftncfmds and <dir>/guide.ckpt (creating dir).
InfluenceFixtureFiles writeInfluenceFixture(const std::string& dir, uint64_t seed = 3);

// Small, fast job parameters for these files: chunks of 4, shards of 2 chunks, LiSSA depth 8.
InfluenceJobParams tinyJobParams(const InfluenceFixtureFiles& files);

}  // namespace ftncfm::test
