// The ROS-free Stage 1 job: shard layout independent of the number of workers, first result
// wins, timed-out shards are reassigned, results survive a JSON round trip, blobs are verified.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "ftncfm_core/blob_cache.h"
#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_influence/influence_job.h"
#include "ftncfm_influence/influence_options.h"
#include "influence_test_data.h"

namespace ftncfm::influence {
namespace {

namespace fs = std::filesystem;

class InfluenceJobTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = test::scratchDir("influence_job");
    files_ = test::writeModelFixture(dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static std::vector<double> scoresOf(const InfluenceResults& r) {
    std::vector<double> s;
    for (const auto& row : r.records) s.push_back(row.base_score);
    return s;
  }

  static std::string dir_;
  static test::ModelFixtureFiles files_;
};
std::string InfluenceJobTest::dir_;
test::ModelFixtureFiles InfluenceJobTest::files_;

TEST_F(InfluenceJobTest, ScoresDoNotDependOnWorkersOrShardOrder) {
  InfluenceScoringJob local(test::tinyJobParams(files_), {}, CancelToken());
  ASSERT_EQ(local.tasks().size(), 2u);
  ASSERT_EQ(local.shards().size(), 6u);  // 18 training samples per task, shards of 8
  local.scoreAllLocally("local", CancelToken());
  const InfluenceResults reference = local.results(0.0);

  // Three "workers" finishing the shards in reverse order, one of them twice (duplicate).
  InfluenceScoringJob distributed(test::tinyJobParams(files_), {}, CancelToken());
  const std::vector<std::string> workers = {"w0", "w1", "w2"};
  for (size_t k = distributed.shards().size(); k-- > 0;) {
    const auto id = static_cast<uint32_t>(k);
    EXPECT_TRUE(distributed.acceptResult(id, distributed.scoreShard(id), workers[k % 3]));
  }
  EXPECT_FALSE(distributed.acceptResult(0, distributed.scoreShard(0), "late"));
  ASSERT_TRUE(distributed.complete());
  const InfluenceResults merged = distributed.results(0.0);

  EXPECT_EQ(scoresOf(merged), scoresOf(reference));  // bit for bit
  ASSERT_EQ(merged.records.size(), 36u);
  std::set<uint32_t> seen;
  for (const auto& row : merged.records) {
    EXPECT_TRUE(seen.insert(row.sample_index).second) << "sample scored twice";
    EXPECT_NE(row.worker_id, "late");
  }
  const Dataset data = loadDatasetCache(files_.dataset_path);
  EXPECT_EQ(seen, std::set<uint32_t>(data.train_indices.begin(), data.train_indices.end()));
  for (size_t s = 0; s < merged.shards.size(); ++s) {
    EXPECT_EQ(merged.shards[s].scored_by, workers[s % 3]);
  }
  // One elite per task (round(0.05 * 18) = 1), the task's best score.
  for (const char* task : {"task_a", "task_b"}) {
    double best = -1e300;
    int elites = 0;
    for (const auto& row : merged.records) {
      if (row.task != task) continue;
      best = std::max(best, row.base_score);
      elites += row.elite;
    }
    EXPECT_EQ(elites, 1);
    for (const auto& row : merged.records) {
      if (row.task == task && row.elite) {
        EXPECT_EQ(row.base_score, best);
      }
    }
  }
}

TEST_F(InfluenceJobTest, ShardSizeIsBitwiseFreeAndChunkSizeChangesOnlyRoundOff) {
  auto one = test::tinyJobParams(files_);
  one.chunks_per_shard = 1;
  InfluenceScoringJob small_shards(one, {}, CancelToken());
  small_shards.scoreAllLocally("a", CancelToken());
  InfluenceScoringJob reference(test::tinyJobParams(files_), {}, CancelToken());
  reference.scoreAllLocally("a", CancelToken());
  const auto ref = scoresOf(reference.results(0));
  EXPECT_EQ(scoresOf(small_shards.results(0)), ref);

  auto other_grid = test::tinyJobParams(files_);
  other_grid.chunk_size = 3;
  InfluenceScoringJob regridded(other_grid, {}, CancelToken());
  regridded.scoreAllLocally("a", CancelToken());
  const auto moved = scoresOf(regridded.results(0));
  ASSERT_EQ(moved.size(), ref.size());
  double largest = 0;
  for (double v : ref) largest = std::max(largest, std::abs(v));
  ASSERT_GT(largest, 0);
  for (size_t i = 0; i < ref.size(); ++i) EXPECT_NEAR(moved[i], ref[i], 1e-6 * largest);
}

TEST_F(InfluenceJobTest, ResultsFileRoundTripsExactly) {
  InfluenceScoringJob job(test::tinyJobParams(files_), {}, CancelToken());
  job.scoreAllLocally("a", CancelToken());
  const InfluenceResults r = job.results(1.5);
  const std::string path = dir_ + "/out/results.json";
  writeInfluenceResults(r, path);
  const InfluenceResults back = readInfluenceResults(path);
  EXPECT_EQ(scoresOf(back), scoresOf(r));
  EXPECT_EQ(back.dataset_id, r.dataset_id);
  EXPECT_EQ(back.model_id, fileChecksum(files_.model_path));
  ASSERT_EQ(back.records.size(), r.records.size());
  EXPECT_EQ(back.records[3].id, r.records[3].id);
  EXPECT_EQ(back.records[3].worker_id, "a");
  EXPECT_EQ(back.shards.size(), r.shards.size());
  EXPECT_EQ(back.tasks.size(), 2u);
  EXPECT_EQ(back.lissa.depth, 8);
  for (const auto& entry : fs::directory_iterator(dir_ + "/out")) {
    EXPECT_EQ(entry.path().filename(), "results.json") << "temporary file left behind";
  }
}

// The Gauss-Newton JVP is part of the recorded settings; a file from before it existed reads as
// forward mode, which is what every such file used.
TEST_F(InfluenceJobTest, ResultsRecordTheGaussNewtonJvp) {
  auto params = test::tinyJobParams(files_);
  params.lissa.gauss_newton_jvp = GaussNewtonJvp::kForwardDifference;
  params.lissa.jvp_relative_step = 3e-4;
  InfluenceScoringJob job(params, {}, CancelToken());
  job.scoreAllLocally("a", CancelToken());
  const std::string path = dir_ + "/out/jvp.json";
  writeInfluenceResults(job.results(1.0), path);
  const InfluenceResults back = readInfluenceResults(path);
  EXPECT_EQ(back.lissa.gauss_newton_jvp, GaussNewtonJvp::kForwardDifference);
  EXPECT_DOUBLE_EQ(back.lissa.jvp_relative_step, 3e-4);

  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  for (const std::string key : {"\"gauss_newton_jvp\"", "\"jvp_relative_step\""}) {
    const size_t at = text.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    text.erase(at, text.find(',', at) + 1 - at);  // the key, its value and its comma
  }
  const std::string old_path = dir_ + "/out/old.json";
  std::ofstream(old_path) << text;
  const InfluenceResults old = readInfluenceResults(old_path);
  EXPECT_EQ(old.lissa.gauss_newton_jvp, GaussNewtonJvp::kForwardMode);
  EXPECT_DOUBLE_EQ(old.lissa.jvp_relative_step, LissaParams{}.jvp_relative_step);
}

TEST_F(InfluenceJobTest, BadRequestsAreClearErrors) {
  auto unknown = test::tinyJobParams(files_);
  unknown.tasks = {"task_z"};
  try {
    InfluenceScoringJob job(unknown, {}, CancelToken());
    FAIL() << "unknown task accepted";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("task_z"), std::string::npos);
  }

  Dataset data = test::tinyTwoTaskDataset();
  for (Sample& s : data.samples) {
    if (s.id.episode == 0) s.task = "task_c";  // training samples only, no validation episode
  }
  auto no_validation = test::tinyJobParams(files_);
  no_validation.dataset_path = dir_ + "/no_validation.ftncfmds";
  saveDatasetCache(data, no_validation.dataset_path);
  try {
    InfluenceScoringJob job(no_validation, {}, CancelToken());
    FAIL() << "task without validation samples accepted";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("task_c"), std::string::npos);
  }

  CancelToken cancelled;
  cancelled.cancel();
  EXPECT_THROW(InfluenceScoringJob(test::tinyJobParams(files_), {}, cancelled), Cancelled);

  InfluenceScoringJob job(test::tinyJobParams(files_), {}, CancelToken());
  EXPECT_THROW(job.acceptResult(0, {1.0}, "a"), std::invalid_argument);  // wrong size
  EXPECT_THROW(job.acceptResult(99, {}, "a"), std::invalid_argument);
  EXPECT_THROW(job.results(0), std::logic_error);
}

// issue 16: all tasks' s_val in one solve equal each task solved alone with the same seed
// (bitwise); per-task seeds (batch_tasks false) are the other, earlier layout.
TEST_F(InfluenceJobTest, BatchedSvalEqualsTaskByTask) {
  const auto params = test::tinyJobParams(files_);
  ASSERT_TRUE(params.batch_tasks);
  const InfluenceScoringJob batched(params, {}, CancelToken());
  const InfluenceEngine& engine = batched.engine();
  const Dataset& data = engine.dataset();
  ASSERT_EQ(batched.tasks().size(), 2u);
  for (const TaskSolution& solved : batched.tasks()) {
    std::vector<size_t> validation;
    for (size_t i : data.validation_indices) {
      if (data.samples[i].task == solved.task) validation.push_back(i);
    }
    const TaskSolution alone =
        engine.solveTask(solved.task, validation, params.lissa, params.lissa.seed);
    EXPECT_EQ(solved.s_val, alone.s_val) << solved.task;  // bitwise
    EXPECT_EQ(solved.scale, alone.scale);
    EXPECT_EQ(solved.final_residual, alone.final_residual);
  }
  EXPECT_NE(batched.tasks()[0].s_val, batched.tasks()[1].s_val);

  auto per_task = params;
  setInfluenceOption(per_task, "batch_tasks", {"false"});
  const InfluenceScoringJob separate(per_task, {}, CancelToken());
  EXPECT_EQ(separate.tasks()[0].s_val, batched.tasks()[0].s_val);  // task 0: seed + 0
  EXPECT_NE(separate.tasks()[1].s_val, batched.tasks()[1].s_val);  // task 1: seed + 1
}

TEST_F(InfluenceJobTest, ScoringMethodOptionReachesTheScores) {
  auto params = test::tinyJobParams(files_);
  EXPECT_EQ(params.scoring_method, ScoringMethod::kForward);  // the default
  setInfluenceOption(params, "scoring_method", {"exact"});
  InfluenceScoringJob exact(params, {}, CancelToken());
  exact.scoreAllLocally("local", CancelToken());
  const auto reference = scoresOf(exact.results(0.0));
  double largest = 0.0;
  for (double x : reference) largest = std::max(largest, std::abs(x));
  ASSERT_GT(largest, 0.0);
  for (const char* method : {"forward", "central_difference"}) {
    setInfluenceOption(params, "scoring_method", {method});
    InfluenceScoringJob job(params, {}, CancelToken());
    job.scoreAllLocally("local", CancelToken());
    const auto scores = scoresOf(job.results(0.0));
    ASSERT_EQ(scores.size(), reference.size());
    EXPECT_NE(scores, reference) << method;  // another computation ...
    // ... the same scores: forward mode to float rounding, the difference to its step (on this
    // untrained ReLU net one sample's step crosses a kink: 1.3 % of its score).
    const double tolerance = std::string(method) == "forward" ? 1e-5 : 2e-2;
    for (size_t i = 0; i < scores.size(); ++i) {
      EXPECT_NEAR(scores[i], reference[i], tolerance * largest) << method << " " << i;
    }
  }
  EXPECT_THROW(setInfluenceOption(params, "scoring_method", {"backward"}), std::invalid_argument);
  setInfluenceOption(params, "central_difference_step", {"0"});
  EXPECT_THROW(params.validateOptions(), std::invalid_argument);
}

TEST_F(InfluenceJobTest, BlobCacheVerifiesWhatItFetches) {
  const std::string checksum = fileChecksum(files_.model_path);
  const uint64_t bytes = fs::file_size(files_.model_path);
  const BlobCache cache(dir_ + "/cache");
  int calls = 0;
  const auto from_file = [&](uint64_t offset, uint64_t* total) {
    ++calls;
    return readFilePiece(files_.model_path, offset, 4096, total);
  };
  EXPECT_FALSE(cache.has(checksum));
  const std::string path = cache.ensure(checksum, bytes, from_file);
  EXPECT_EQ(fileChecksum(path), checksum);
  EXPECT_EQ(calls, static_cast<int>((bytes + 4095) / 4096));
  cache.ensure(checksum, bytes, from_file);  // cached: no further calls
  EXPECT_EQ(calls, static_cast<int>((bytes + 4095) / 4096));

  const std::string wrong = "0123456789abcdef";
  EXPECT_THROW(cache.ensure(wrong, bytes, from_file), std::runtime_error);
  EXPECT_FALSE(cache.has(wrong));
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_ + "/cache"), fs::directory_iterator()), 1);
  EXPECT_THROW(cache.pathFor("../etc/passwd"), std::invalid_argument);
}

}  // namespace
}  // namespace ftncfm::influence
