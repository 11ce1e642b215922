// A worker crashing in the middle of its shard, a cancelled goal and a bad goal.
#include <ftncfm_msgs/PipelineStatus.h>
#include <sys/stat.h>

#include <algorithm>
#include <fstream>
#include <mutex>
#include <set>

#include "influence_node_client.h"

namespace ftncfm::influence {
namespace {

namespace fs = std::filesystem;

class InfluenceFaults : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = test::scratchDir("influence_faults");
    files_ = test::writeModelFixture(dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override { ASSERT_TRUE(client_.connect(60.0)); }

  test::ScoreClient client_{"/influence_coordinator/score_influence"};
  static std::string dir_;
  static test::ModelFixtureFiles files_;
};
std::string InfluenceFaults::dir_;
test::ModelFixtureFiles InfluenceFaults::files_;

// Runs first (gtest keeps the order of definition), while influence_worker_dies is still alive.
TEST_F(InfluenceFaults, ShardOfAWorkerThatDiesMidShardIsReassignedAndScoredOnce) {
  const std::string output = dir_ + "/reassigned/influence.json";
  ASSERT_NE(client_.run(test::tinyGoal(files_, output), 180.0),
            actionlib::SimpleClientGoalState::LOST);
  const auto result = client_.result();
  ASSERT_TRUE(result->success) << result->error;

  const InfluenceResults saved = readInfluenceResults(output);
  EXPECT_EQ(test::scoresOf(saved), test::referenceScores(files_));  // nothing lost or doubled
  std::set<uint32_t> seen;
  for (const auto& row : saved.records) {
    EXPECT_TRUE(seen.insert(row.sample_index).second) << "sample scored twice";
  }
  EXPECT_EQ(seen.size(), saved.records.size());

  // The crashed worker held a shard it never finished; another worker scored it.
  bool reassigned = false;
  for (const auto& shard : saved.shards) {
    ASSERT_FALSE(shard.attempts.empty());
    if (shard.attempts.front() == "influence_worker_dies" && shard.attempts.size() > 1) {
      reassigned = true;
      EXPECT_EQ(shard.scored_by, "influence_worker_slow");
    }
  }
  EXPECT_TRUE(reassigned) << "influence_worker_dies never held a shard it could not finish";
  // Every record names the worker whose result of its shard was used.
  size_t position = 0;
  for (const auto& shard : saved.shards) {
    for (uint32_t k = shard.begin; k < shard.end; ++k, ++position) {
      ASSERT_LT(position, saved.records.size());
      EXPECT_EQ(saved.records[position].worker_id, shard.scored_by);
    }
  }
}

TEST_F(InfluenceFaults, CancelLeavesNoResultsFile) {
  ros::NodeHandle nh;
  std::mutex mutex;
  uint8_t status = 255;
  auto status_sub = nh.subscribe<ftncfm_msgs::PipelineStatus>(
      "/influence_coordinator/score_influence/status_summary", 5,
      [&](const ftncfm_msgs::PipelineStatus::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        status = msg->state;
      });
  const std::string out_dir = dir_ + "/cancelled";
  client_.send(test::tinyGoal(files_, out_dir + "/influence.json"));
  const bool scoring = test::waitForScoringStage(client_, 90.0);
  ASSERT_TRUE(scoring) << "no scoring feedback before the deadline";
  client_.client().cancelGoal();
  ASSERT_TRUE(client_.wait(90.0));
  EXPECT_EQ(client_.state(), actionlib::SimpleClientGoalState::PREEMPTED);
  EXPECT_FALSE(client_.result()->success);
  EXPECT_FALSE(fs::exists(out_dir + "/influence.json"));
  if (fs::exists(out_dir)) {
    EXPECT_TRUE(fs::is_empty(out_dir)) << "temporary file left behind";
  }
  // The latched status may trail the result.
  EXPECT_TRUE(test::waitUntil(
      [&] {
        std::lock_guard<std::mutex> lock(mutex);
        return status == ftncfm_msgs::PipelineStatus::CANCELLED;
      },
      10.0))
      << "no CANCELLED status";
}

TEST_F(InfluenceFaults, UnknownTaskAbortsWithItsName) {
  auto goal = test::tinyGoal(files_, dir_ + "/bad/influence.json");
  goal.tasks = {"no_such_task"};
  EXPECT_EQ(client_.run(goal, 90.0), actionlib::SimpleClientGoalState::ABORTED);
  EXPECT_NE(client_.result()->error.find("no_such_task"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir_ + "/bad/influence.json"));
}

// Issue 15: an output path that cannot be written aborts the goal at once, naming it, before the
// files are loaded and s_val is solved (it failed after the whole scoring); a missing input too.
TEST_F(InfluenceFaults, AnOutputThatCannotBeWrittenAbortsTheGoalBeforeLoading) {
  std::ofstream(dir_ + "/a_file") << "x";
  ASSERT_EQ(::mkfifo((dir_ + "/a_fifo").c_str(), 0644), 0);
  const std::vector<std::pair<std::string, std::string>> bad = {
      {dir_ + "/a_file/influence.json", "output_path '" + dir_ +
                                            "/a_file/influence.json' cannot be written (" + dir_ +
                                            "/a_file is not a folder)"},
      {dir_, "output_path '" + dir_ + "' cannot be written (it is a folder)"},
      // A FIFO for /dev/full (not a regular file), which a broken check would replace.
      {dir_ + "/a_fifo",
       "output_path '" + dir_ + "/a_fifo' cannot be written (not a regular file)"},
  };
  for (const auto& [output, reason] : bad) {
    SCOPED_TRACE(output);
    EXPECT_EQ(client_.run(test::tinyGoal(files_, output), 60.0),
              actionlib::SimpleClientGoalState::ABORTED);
    EXPECT_NE(client_.result()->error.find(reason), std::string::npos) << client_.result()->error;
    for (const auto& f : client_.feedback()) EXPECT_NE(f.progress.stage, "load");
  }
  auto missing = test::tinyGoal(files_, dir_ + "/missing/influence.json");
  missing.model_path = dir_ + "/no_such.ckpt";
  EXPECT_EQ(client_.run(missing, 60.0), actionlib::SimpleClientGoalState::ABORTED);
  EXPECT_NE(client_.result()->error.find("model_path '" + dir_ +
                                         "/no_such.ckpt' does not exist or is not a file"),
            std::string::npos)
      << client_.result()->error;
}

}  // namespace
}  // namespace ftncfm::influence

int main(int argc, char** argv) {
  return ftncfm::test::runNodeTests(argc, argv, "test_influence_faults");
}
