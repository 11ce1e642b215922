// The pieces between a data set and the distiller: weights file, real task data from the training
// split (with its p), the selection baselines. The weights-to-p mapping itself: ftncfm_core's
// test_sampling_probabilities.
#include <ATen/ATen.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <numeric>
#include <set>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_distill/real_data.h"
#include "ftncfm_distill/sample_weights.h"
#include "ftncfm_distill/selection.h"
#include "ftncfm_distill/task_budgets.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "weights_fixture.h"

namespace ftncfm::distill {
namespace {

RealDataOptions sixteen(RealWeighting weighting = RealWeighting::kUniform,
                        const SampleWeights* weights = nullptr) {
  RealDataOptions options;
  options.image_width = options.image_height = 16;
  options.weighting = weighting;
  options.weights = weights;
  return options;
}

TEST(SampleWeights, ReadsTheResultsFileAndRefusesBadOnes) {
  ftncfm::test::TempDir dir("distill_weights");
  const Dataset data = ftncfm::test::tinyTwoTaskDataset();
  const std::string path = dir.file("influence.json");
  test::writeWeightsFile(path, data, datasetId(data), test::testScore);
  const SampleWeights base = readSampleWeights(path);
  EXPECT_EQ(base.dataset_id, datasetId(data));
  ASSERT_EQ(base.by_id.size(), data.train_indices.size());
  const Sample& first = data.samples[data.train_indices[0]];
  EXPECT_DOUBLE_EQ(base.by_id.at(first.id.str()), test::testScore(0, first));
  const SampleWeights refined = readSampleWeights(path, "refined_weight");
  EXPECT_DOUBLE_EQ(refined.by_id.at(first.id.str()), 2.0 * test::testScore(0, first));
  EXPECT_THROW(readSampleWeights(path, "score_i"), std::invalid_argument);
  EXPECT_THROW(readSampleWeights(dir.file("missing.json")), std::runtime_error);

  std::ofstream(dir.file("other.json")) << R"({"format": "something_else", "version": 1})";
  EXPECT_THROW(readSampleWeights(dir.file("other.json")), std::runtime_error);
  std::ofstream(dir.file("twice.json"))
      << R"({"format": "ftncfm_influence_results", "version": 1, "dataset_id": "x", "records": [)"
      << R"({"id": "a/0/0", "base_score": 1}, {"id": "a/0/0", "base_score": 2}]})";
  try {
    readSampleWeights(dir.file("twice.json"));
    FAIL() << "a repeated id was accepted";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what()).find("repeats sample id a/0/0"), std::string::npos);
  }
  std::ofstream(dir.file("nofield.json"))
      << R"({"format": "ftncfm_influence_results", "version": 1, "dataset_id": "x", "records": [)"
      << R"({"id": "a/0/0"}]})";
  EXPECT_THROW(readSampleWeights(dir.file("nofield.json")), std::runtime_error);
}

TEST(RealData, TrainingSplitOnlyTasksByNameRowsInDataOrder) {
  const Dataset data = ftncfm::test::tinyTwoTaskDataset();
  const RealTaskSet set = buildRealTasks(data, sixteen());
  ASSERT_EQ(set.tasks.size(), 2u);
  EXPECT_EQ(set.tasks[0].task, "task_a");
  EXPECT_EQ(set.tasks[1].task, "task_b");
  const std::set<size_t> validation(data.validation_indices.begin(), data.validation_indices.end());
  ASSERT_FALSE(validation.empty());
  size_t rows = 0;
  for (size_t t = 0; t < set.tasks.size(); ++t) {
    const RealTaskData& task = set.tasks[t];
    EXPECT_NO_THROW(validate(task));
    EXPECT_EQ(task.task_index, static_cast<int64_t>(t));
    EXPECT_EQ(task.images.scalar_type(), at::kByte);
    EXPECT_EQ(task.images.sizes().vec(), (std::vector<int64_t>{task.size(), 3, 16, 16}));
    EXPECT_TRUE(std::is_sorted(set.indices[t].begin(), set.indices[t].end()));
    for (int64_t row = 0; row < task.size(); ++row) {
      const size_t index = set.indices[t][static_cast<size_t>(row)];
      const Sample& s = data.samples[index];
      EXPECT_EQ(validation.count(index), 0u) << "validation sample " << s.id.str();
      EXPECT_EQ(s.task, task.task);
      EXPECT_EQ(task.ids[static_cast<size_t>(row)], s.id.str());
      EXPECT_EQ(task.row_instructions[static_cast<size_t>(row)], s.obs.instruction);
      // pixel (x = 3, y = 5), channel 1; the state and action rows as recorded
      EXPECT_EQ(task.images[row][1][5][3].item<int>(), s.obs.image.pixel(3, 5)[1]);
      for (size_t d = 0; d < s.obs.state.size(); ++d) {
        EXPECT_EQ(task.states[row][static_cast<int64_t>(d)].item<float>(), s.obs.state[d]);
      }
      for (size_t d = 0; d < s.action.size(); ++d) {
        EXPECT_EQ(task.actions[row][static_cast<int64_t>(d)].item<float>(), s.action[d]);
      }
      EXPECT_FLOAT_EQ(task.probabilities[row].item<float>(),
                      1.0f / static_cast<float>(task.size()));
    }
    EXPECT_TRUE(set.weights[t].empty());
    rows += static_cast<size_t>(task.size());
  }
  EXPECT_EQ(rows, data.train_indices.size());
  EXPECT_EQ(set.counts(), (std::vector<int64_t>{set.tasks[0].size(), set.tasks[1].size()}));

  // Another input size goes through the project's resize.
  RealDataOptions eight = sixteen();
  eight.image_width = eight.image_height = 8;
  EXPECT_EQ(buildRealTasks(data, eight).tasks[0].images.sizes().vec(),
            (std::vector<int64_t>{set.tasks[0].size(), 3, 8, 8}));
  EXPECT_THROW(buildRealTasks(data, RealDataOptions{}), std::invalid_argument);
  Dataset untrained = data;
  untrained.train_indices.clear();
  EXPECT_THROW(buildRealTasks(untrained, sixteen()), std::invalid_argument);
}

TEST(RealData, ProbabilitiesFromWeightsPerTaskAndPermuted) {
  ftncfm::test::TempDir dir("distill_real_weights");
  const Dataset data = ftncfm::test::tinyTwoTaskDataset();
  const std::string path = dir.file("influence.json");
  test::writeWeightsFile(path, data, datasetId(data), test::testScore);
  const SampleWeights weights = readSampleWeights(path);
  EXPECT_THROW(buildRealTasks(data, sixteen(RealWeighting::kWeights)), std::invalid_argument);

  const RealTaskSet set =
      buildRealTasks(data, sixteen(RealWeighting::kWeights, &weights), datasetId(data));
  for (size_t t = 0; t < set.tasks.size(); ++t) {
    std::vector<double> w;
    for (const auto& id : set.tasks[t].ids) w.push_back(weights.by_id.at(id));
    EXPECT_EQ(set.weights[t], w);
    const auto p = samplingProbabilities(w, 0.05);  // per task, floor gamma / N_t
    for (size_t i = 0; i < p.size(); ++i) {
      EXPECT_FLOAT_EQ(set.tasks[t].probabilities[static_cast<int64_t>(i)].item<float>(),
                      static_cast<float>(p[i]));
    }
    EXPECT_NEAR(set.tasks[t].probabilities.sum().item<double>(), 1.0, 1e-6);
  }

  // random_weights: the same multiset of p per task, shuffled by the seed.
  RealDataOptions permuted = sixteen(RealWeighting::kPermuted, &weights);
  permuted.seed = 7;
  const RealTaskSet a = buildRealTasks(data, permuted);
  const RealTaskSet b = buildRealTasks(data, permuted);
  permuted.seed = 8;
  const RealTaskSet c = buildRealTasks(data, permuted);
  bool moved = false, differs = false;
  for (size_t t = 0; t < set.tasks.size(); ++t) {
    EXPECT_TRUE(at::equal(a.tasks[t].probabilities, b.tasks[t].probabilities));
    EXPECT_TRUE(at::equal(std::get<0>(a.tasks[t].probabilities.sort()),
                          std::get<0>(set.tasks[t].probabilities.sort())));
    moved = moved || !at::equal(a.tasks[t].probabilities, set.tasks[t].probabilities);
    differs = differs || !at::equal(a.tasks[t].probabilities, c.tasks[t].probabilities);
  }
  EXPECT_TRUE(moved);
  EXPECT_TRUE(differs);

  // uniform_ncfm with a weights file: p uniform, w still recorded for the manifest.
  const RealTaskSet uniform = buildRealTasks(data, sixteen(RealWeighting::kUniform, &weights));
  EXPECT_EQ(uniform.weights[0], set.weights[0]);
  EXPECT_FLOAT_EQ(uniform.tasks[0].probabilities[0].item<float>(), 1.0f / uniform.tasks[0].size());

  // A weights file of another data set, or one that misses a training sample, is refused.
  EXPECT_THROW(buildRealTasks(data, sixteen(RealWeighting::kWeights, &weights), "0123456789abcdef"),
               std::invalid_argument);
  SampleWeights partial = weights;
  const std::string lost = data.samples[data.train_indices[3]].id.str();
  partial.by_id.erase(lost);
  try {
    buildRealTasks(data, sixteen(RealWeighting::kWeights, &partial));
    FAIL() << "a missing weight was accepted";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find(lost), std::string::npos) << error.what();
  }
}

TEST(RealData, TaskInstructionIsTheMostFrequent) {
  EXPECT_EQ(taskInstruction({"b", "a", "a", "b", "c", "a"}), "a");
  EXPECT_EQ(taskInstruction({"x", "y"}), "x");  // tie: first seen
  EXPECT_EQ(taskInstruction({}), "");
}

TEST(Selection, RandomIsSeededDistinctAndBudgeted) {
  const std::vector<int64_t> counts = {18, 18, 5};
  const std::vector<int64_t> budgets = taskBudgets(counts, 0.2);
  const auto a = selectRandom(counts, budgets, 42);
  EXPECT_EQ(a, selectRandom(counts, budgets, 42));
  EXPECT_NE(a, selectRandom(counts, budgets, 43));
  for (size_t t = 0; t < counts.size(); ++t) {
    ASSERT_EQ(static_cast<int64_t>(a[t].size()), budgets[t]);
    EXPECT_TRUE(std::is_sorted(a[t].begin(), a[t].end()));
    EXPECT_EQ(std::set<int64_t>(a[t].begin(), a[t].end()).size(), a[t].size());
    for (int64_t row : a[t]) EXPECT_TRUE(row >= 0 && row < counts[t]);
  }
  const auto all = selectRandom({4}, {4}, 1);
  EXPECT_EQ(all[0], (std::vector<int64_t>{0, 1, 2, 3}));
  EXPECT_THROW(selectRandom({3}, {4}, 1), std::invalid_argument);
  EXPECT_THROW(selectRandom({3, 3}, {1}, 1), std::invalid_argument);
}

TEST(Selection, TopKTakesTheHighestTiesToTheLowerRow) {
  const auto rows = selectTopK({{0.5, 2.0, -1.0, 2.0, 1.0}, {3.0}}, {3, 1});
  EXPECT_EQ(rows[0], (std::vector<int64_t>{1, 3, 4}));
  EXPECT_EQ(rows[1], (std::vector<int64_t>{0}));
  EXPECT_THROW(selectTopK({{1.0}}, {2}), std::invalid_argument);
}

}  // namespace
}  // namespace ftncfm::distill
