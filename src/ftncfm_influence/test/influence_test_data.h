// The influence tests' small job on the shared model fixture (ftncfm_models test_support): chunks
// of 4, shards of 2 chunks, LiSSA depth 8.
#pragma once

#include "ftncfm_influence/influence_job.h"
#include "ftncfm_models/test_support/tiny_model.h"

namespace ftncfm::test {

inline influence::InfluenceJobParams tinyJobParams(const test::ModelFixtureFiles& files) {
  influence::InfluenceJobParams p;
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
