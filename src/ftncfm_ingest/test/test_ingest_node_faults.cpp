// Issue 15 item 6 for ingest_node serving IngestBags: a goal cancelled midway ends PREEMPTED (it
// ran to SUCCEEDED before: bags of under 256 messages never reached the cancel check) and
// leaves the previous cache at its cache_path byte for byte (nothing half-written, no temporary);
// the node killed with SIGKILL midway writes nothing, and the relaunched node given the same goal
// writes the cache of an uninterrupted run byte for byte (the ingest starts over: it is short and
// has no resume); past a file-size limit the goal is ABORTED and the previous cache kept; a goal
// running when the master restarts finishes, then the node exits to be started again. The tests run
// their own master and the node.
#include <ftncfm_msgs/IngestBagsAction.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "ftncfm_core/test_support/file_bytes.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_ingest/synthetic_bag.h"
#include "ftncfm_ros/master_watch.h"
#include "ftncfm_ros/test_support/action_test_client.h"
#include "ftncfm_ros/test_support/own_master.h"

namespace ftncfm::ingest {
namespace {

namespace fs = std::filesystem;
using IngestClient = test::ActionTestClient<ftncfm_msgs::IngestBagsAction>;

using ftncfm::test::fileBytes;

// Sends the goal and waits for its first progress past zero: the goal is then mid-ingest.
bool startAndWaitForProgress(IngestClient& client, const ftncfm_msgs::IngestBagsGoal& goal) {
  client.send(goal);
  return client.waitForProgress("ingest", 1, 60.0);
}

class IngestNodeFaults : public ::testing::Test {
 protected:
  // Enough bags that a goal is still reading them when its first progress arrives.
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("ingest_node_faults");
    SyntheticEpisode episode;
    episode.steps = 12;
    episode.width = episode.height = 64;
    episode.markers = true;
    writeOneEpisodeBags(dir_->file("bags"), 200, episode);
  }
  static void TearDownTestSuite() { delete dir_; }

  void SetUp() override {
    master_ = test::startOwnMaster(120.0);
    ASSERT_TRUE(master_) << "no master";
    ros::start();
    launch();
  }
  // prefix: a command the node runs under (prlimit with a file-size limit).
  void launch(std::vector<std::string> prefix = {}) {
    prefix.insert(prefix.end(), {INGEST_NODE_BIN, "__name:=ingest_node", "_serve_action:=true"});
    node_ = std::make_unique<test::ChildGroup>(prefix, dir_->file("ingest_node.log"));
    client_ = std::make_unique<IngestClient>("/ingest_node/ingest_bags");
    ASSERT_TRUE(client_->connect(120.0)) << fileBytes(dir_->file("ingest_node.log"));
  }
  static ftncfm_msgs::IngestBagsGoal goal(const std::string& cache) {
    ftncfm_msgs::IngestBagsGoal g;
    g.bag_paths = {dir_->file("bags")};
    g.cache_path = cache;
    return g;
  }
  static void expectOnlyFile(const std::string& folder, const std::string& name) {
    for (const auto& entry : fs::directory_iterator(folder)) {
      EXPECT_EQ(entry.path().filename().string(), name) << "left in " << folder;
    }
  }

  static test::TempDir* dir_;
  std::unique_ptr<test::ChildGroup> master_, node_;
  std::unique_ptr<IngestClient> client_;
};
test::TempDir* IngestNodeFaults::dir_ = nullptr;

TEST_F(IngestNodeFaults, ACancelledGoalLeavesThePreviousCacheWhole) {
  const std::string cache = dir_->file("cancelled/data.ftds");
  ASSERT_EQ(client_->run(goal(cache), 120.0), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client_->result()->error;
  const std::string previous = fileBytes(cache);
  ASSERT_FALSE(previous.empty());
  ASSERT_TRUE(startAndWaitForProgress(*client_, goal(cache)));
  ASSERT_FALSE(client_->state().isDone()) << "the goal ended before the cancel";
  client_->client().cancelGoal();
  ASSERT_TRUE(client_->wait(60.0)) << "no result after the cancel";
  EXPECT_EQ(client_->state(), actionlib::SimpleClientGoalState::PREEMPTED)
      << client_->state().toString() << ": " << client_->result()->error;
  EXPECT_TRUE(fileBytes(cache) == previous) << "the previous cache changed";
  expectOnlyFile(dir_->file("cancelled"), "data.ftds");
}

TEST_F(IngestNodeFaults, ARelaunchedNodeWritesTheUninterruptedCache) {
  const std::string whole = dir_->file("whole/data.ftds");
  ASSERT_EQ(client_->run(goal(whole), 120.0), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client_->result()->error;
  const std::string cache = dir_->file("killed/data.ftds");
  ASSERT_TRUE(startAndWaitForProgress(*client_, goal(cache)));
  ASSERT_FALSE(client_->state().isDone()) << "the goal ended before the kill";
  client_.reset();
  node_->kill();
  EXPECT_FALSE(fs::exists(cache));
  if (fs::exists(dir_->file("killed"))) {
    EXPECT_TRUE(fs::is_empty(dir_->file("killed")));
  }

  launch();
  ASSERT_EQ(client_->run(goal(cache), 120.0), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client_->result()->error;
  EXPECT_TRUE(fileBytes(cache) == fileBytes(whole)) << "the relaunched node's cache differs";
  expectOnlyFile(dir_->file("killed"), "data.ftds");
}

// Past a file-size limit (the node under `prlimit --fsize`, half the previous cache): the goal is
// ABORTED naming the cache and the reason, the previous cache byte for byte, no temporary left,
// and the node serves the next goal.
TEST_F(IngestNodeFaults, AFileSizeLimitAbortsTheGoalAndKeepsThePreviousCache) {
  const std::string cache = dir_->file("limited/data.ftds");
  ASSERT_EQ(client_->run(goal(cache), 120.0), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client_->result()->error;
  const std::string previous = fileBytes(cache);
  client_.reset();
  node_->kill();
  launch({"prlimit", "--fsize=" + std::to_string(previous.size() / 2)});
  ASSERT_EQ(client_->run(goal(cache), 120.0), actionlib::SimpleClientGoalState::ABORTED)
      << client_->state().toString();
  const std::string error = client_->result()->error;
  EXPECT_NE(error.find(cache), std::string::npos) << error;
  EXPECT_NE(error.find("File too large"), std::string::npos) << error;
  EXPECT_TRUE(fileBytes(cache) == previous) << "the previous cache changed";
  expectOnlyFile(dir_->file("limited"), "data.ftds");
  EXPECT_FALSE(node_->waitExit(0.0)) << "the node died instead of reporting";
}

// The master killed and started again while a goal runs (the node held with SIGSTOP meanwhile, so
// the goal is surely mid-ingest): the goal still SUCCEEDS with the uninterrupted cache, its result
// reaching the client over the connection it has, and then the node, out of reach of the new
// master, exits with kExitMasterRestarted to be started again.
TEST_F(IngestNodeFaults, AGoalRunningWhenTheMasterRestartsFinishesThenTheNodeExits) {
  const std::string whole = dir_->file("whole_restart/data.ftds");
  ASSERT_EQ(client_->run(goal(whole), 120.0), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client_->result()->error;
  const std::string cache = dir_->file("restart/data.ftds");
  ASSERT_TRUE(startAndWaitForProgress(*client_, goal(cache)));
  node_->signal(SIGSTOP);
  ASSERT_FALSE(client_->state().isDone()) << "the goal ended before the restart";
  ASSERT_TRUE(test::restartOwnMaster(master_, 120.0)) << "the master did not restart";
  node_->signal(SIGCONT);
  ASSERT_TRUE(client_->wait(120.0)) << "no result after the restart";
  EXPECT_EQ(client_->state(), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client_->result()->error;
  EXPECT_TRUE(fileBytes(cache) == fileBytes(whole)) << "the cache differs";
  const auto status = node_->waitExit(60.0);
  ASSERT_TRUE(status) << "the node still runs: " << fileBytes(dir_->file("ingest_node.log"));
  EXPECT_EQ(*status, ftncfm_ros::kExitMasterRestarted);
}

}  // namespace
}  // namespace ftncfm::ingest

int main(int argc, char** argv) {
  return ftncfm::test::runOwnMasterTests(argc, argv, "test_ingest_node_faults");
}
