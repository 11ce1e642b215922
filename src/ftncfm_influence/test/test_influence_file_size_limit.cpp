// Issue 15 item 6: stage 1's nodes past a file-size limit (RLIMIT_FSIZE, set by `prlimit`, as a
// quota or `ulimit -f` would). SIGXFSZ would end a node without a word; both nodes ignore it, so
// the write fails with EFBIG and the node says which file. The coordinator's goal is ABORTED with
// the results file and the reason, the previous results stay whole; a worker that cannot cache a
// blob reports it, stays alive, and the job finishes on the other worker. The test runs its own
// master and nodes.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <string>

#include "ftncfm_influence/influence_results.h"
#include "ftncfm_ros/test_support/own_master.h"
#include "influence_node_client.h"

namespace ftncfm::influence {
namespace {

namespace fs = std::filesystem;

std::string contents(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::vector<std::string> underFileSizeLimit(size_t bytes, std::vector<std::string> argv) {
  argv.insert(argv.begin(), {"prlimit", "--fsize=" + std::to_string(bytes), "--"});
  return argv;
}

// A worker named after its work folder's last component (two workers of one name would replace
// each other).
std::vector<std::string> workerArgs(const std::string& work_dir) {
  return {WORKER_BIN, "__name:=" + fs::path(work_dir).filename().string(), "_work_dir:=" + work_dir,
          "_heartbeat_rate:=10.0", "_poll_period:=0.2"};
}

class InfluenceFileSizeLimit : public ::testing::Test {
 protected:
  void SetUp() override {
    files_ = test::writeModelFixture(dir_.file("fixture"));
    master_ = test::startOwnMaster(120.0);
    ASSERT_TRUE(master_) << "no master";
    ros::start();
    test::setTinyCoordinatorParams(ns_);
  }

  test::TempDir dir_{"influence_file_size_limit", test::TempDir::kPerTest};
  test::ModelFixtureFiles files_;
  std::unique_ptr<test::ChildGroup> master_;
  const std::string ns_ = "/influence_coordinator/";
};

TEST_F(InfluenceFileSizeLimit, TheCoordinatorAbortsTheGoalNamingTheFileAndKeepsThePreviousResults) {
  const std::string output = dir_.file("out/influence.json");
  test::ChildGroup worker(workerArgs(dir_.file("worker")));
  {
    test::ChildGroup coordinator({COORDINATOR_BIN});
    test::ScoreClient client(ns_ + "score_influence");
    ASSERT_TRUE(client.connect(120.0));
    ASSERT_NE(client.run(test::tinyGoal(files_, output), 120.0),
              actionlib::SimpleClientGoalState::LOST);
    ASSERT_TRUE(client.result()->success) << client.result()->error;
  }
  const std::string previous = contents(output);
  ASSERT_GT(previous.size(), 2048u);

  // Room for the journal (a few hundred bytes per shard), not for the results.
  const size_t limit = previous.size() / 2;
  test::ChildGroup coordinator(underFileSizeLimit(limit, {COORDINATOR_BIN}));
  test::ScoreClient client(ns_ + "score_influence");
  ASSERT_TRUE(client.connect(120.0));
  auto goal = test::tinyGoal(files_, output);
  goal.seed += 1;  // a new job, not the finished one again
  ASSERT_NE(client.run(goal, 120.0), actionlib::SimpleClientGoalState::LOST);
  EXPECT_EQ(client.state(), actionlib::SimpleClientGoalState::ABORTED);
  EXPECT_NE(client.result()->error.find("cannot write '" + output + "': File too large"),
            std::string::npos)
      << client.result()->error;
  EXPECT_EQ(contents(output), previous) << "the previous results were not kept whole";
  for (const auto& entry : fs::directory_iterator(fs::path(output).parent_path())) {
    const std::string name = entry.path().filename().string();
    EXPECT_TRUE(name == "influence.json" || name == "influence.json.journal") << name;
  }
  // The node lives on for the next goal (the signal would have ended it).
  EXPECT_EQ(coordinator.waitExit(0.5), std::nullopt);
}

TEST_F(InfluenceFileSizeLimit, AWorkerThatCannotCacheABlobSaysSoAndTheOtherWorkerFinishes) {
  ASSERT_GT(fs::file_size(files_.dataset_path), 8192u);
  const std::string limited_log = dir_.file("limited_worker.log");
  test::ChildGroup limited(underFileSizeLimit(4096, workerArgs(dir_.file("limited"))), limited_log);
  test::ChildGroup coordinator({COORDINATOR_BIN});
  test::ScoreClient client(ns_ + "score_influence");
  ASSERT_TRUE(client.connect(120.0));
  const std::string output = dir_.file("out/influence.json");
  client.send(test::tinyGoal(files_, output));
  // The limited worker has tried (and failed) before the healthy one exists, so the failure is
  // certain, not a race the healthy worker may win.
  ASSERT_TRUE(test::waitUntil(
      [&] { return contents(limited_log).find("File too large") != std::string::npos; }, 120.0))
      << contents(limited_log);
  test::ChildGroup healthy(workerArgs(dir_.file("healthy")));
  ASSERT_TRUE(client.wait(120.0));
  ASSERT_TRUE(client.result()->success) << client.result()->error;
  EXPECT_EQ(test::scoresOf(readInfluenceResults(output)), test::referenceScores(files_));

  const std::string log = contents(limited_log);
  EXPECT_NE(log.find("failed: cannot write the blob cache file '" + dir_.file("limited") + "/"),
            std::string::npos)
      << log;
  EXPECT_EQ(limited.waitExit(0.5), std::nullopt) << "the limited worker died: " << log;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir_.file("limited")), fs::directory_iterator()),
            0)
      << "a partial blob stayed in the limited worker's cache";
}

}  // namespace
}  // namespace ftncfm::influence

int main(int argc, char** argv) {
  return ftncfm::test::runOwnMasterTests(argc, argv, "test_influence_file_size_limit");
}
