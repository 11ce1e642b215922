// Shared by the stage-2 job test and the contrast_node rostest: a small recorded data set (the
// project's recorder, then ingest, so samples carry scene specs and scene states), a freshly
// initialized tiny guide model, and stage-1 records with a few elites per task. Test use only.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "ftncfm_core/dataset.h"
#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_influence/influence_results.h"
#include "ftncfm_ingest/ingest.h"
#include "ftncfm_models/policy_model.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "ftncfm_sim/demo_recorder.h"

namespace ftncfm::contrast::test {

// The recorder's camera in the fixture (the job's render_width / render_height must match).
constexpr int kFixtureRenderSize = 64;

struct ContrastFixture {
  std::string dataset_path;
  std::string model_path;
  std::string influence_path;
  size_t elites = 0;
};

// A base score that varies by sample and takes both signs.
inline double fixtureBaseScore(size_t position) {
  return static_cast<double>((position * 7) % 11) - 3.0;
}

// Stage-1 records over the training split: every `elite_every`-th training sample of each task is
// an elite (so each task has some), base scores from fixtureBaseScore.
inline influence::InfluenceResults fixtureRecords(const Dataset& data, const std::string& dataset_id,
                                                  size_t elite_every) {
  influence::InfluenceResults r;
  r.dataset_id = dataset_id;
  r.model_id = "fixture";
  r.elite_fraction = 1.0 / static_cast<double>(elite_every);
  for (size_t k = 0; k < data.train_indices.size(); ++k) {
    const size_t index = data.train_indices[k];
    const Sample& s = data.samples[index];
    influence::InfluenceRow row;
    row.id = s.id;
    row.task = s.task;
    row.sample_index = static_cast<uint32_t>(index);
    row.base_score = fixtureBaseScore(k);
    row.elite = s.id.step % elite_every == elite_every / 2;
    row.refined_weight = row.base_score;
    row.worker_id = "fixture";
    r.records.push_back(row);
  }
  return r;
}

// Records `episodes_per_task` episodes of each task (default: one task per family), ingests them
// at 16 x 16 (the tiny model's input) with half of each task's episodes for validation, and
// writes data.ftds, guide.ckpt and influence.json into dir.
inline ContrastFixture writeContrastFixture(const std::string& dir,
                                            std::vector<std::string> tasks = {},
                                            uint32_t episodes_per_task = 2,
                                            size_t elite_every = 8) {
  namespace fs = std::filesystem;
  fs::create_directories(dir);
  if (tasks.empty()) tasks = {"reach_red_cube", "push_red_cube_left_of_plate", "pick_ball_into_bowl"};
  sim::DemoRecorderParams recorder;
  recorder.render.width = recorder.render.height = kFixtureRenderSize;
  sim::RecordRequest request;
  request.tasks = tasks;
  request.episodes_per_task = episodes_per_task;
  request.seed = 31;
  request.output_dir = dir + "/bags";
  CancelToken never;
  const sim::RecordOutcome recorded = sim::DemoRecorder(recorder).record(request, {}, never);

  ingest::IngestParams params;
  params.bag_paths = recorded.bags;
  params.image_width = params.image_height = 16;
  params.validation_fraction = 0.5;
  ContrastFixture f;
  f.dataset_path = dir + "/data.ftds";
  f.model_path = dir + "/guide.ckpt";
  f.influence_path = dir + "/influence.json";
  const std::string id = saveDatasetCache(ingest::ingestBags(params).dataset, f.dataset_path);
  const Dataset data = loadDatasetCache(f.dataset_path);
  models::PolicyModel::forData(ftncfm::test::tinyModelConfig(ftncfm::test::kFixtureModelWidth), data,
                               data.train_indices, 5)
      .save(f.model_path);
  const influence::InfluenceResults records = fixtureRecords(data, id, elite_every);
  for (const auto& row : records.records) f.elites += row.elite ? 1 : 0;
  influence::writeInfluenceResults(records, f.influence_path);
  return f;
}

}  // namespace ftncfm::contrast::test
