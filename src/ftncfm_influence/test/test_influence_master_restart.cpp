// Issue 15: the ROS master restarted under a running stage-1 job. roscpp never registers again
// with a new master, so the workers can no longer find request_shard / submit_shard and the job
// would wait for ever; the coordinator ends the goal instead (ABORTED, the reason), and the client,
// whose action connection outlives the master, receives it. The test runs its own master (on a
// port of its own), the coordinator and one slow worker, and restarts the master mid-scoring;
// then a coordinator and a worker started under the new master take the same goal and resume it
// from the journal the aborted one kept: bit for bit the uninterrupted scores, nothing scored
// twice.
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include "ftncfm_influence/influence_journal.h"
#include "ftncfm_influence/influence_results.h"
#include "ftncfm_ros/master_watch.h"
#include "ftncfm_ros/test_support/own_master.h"
#include "influence_node_client.h"

namespace ftncfm::influence {
namespace {

namespace fs = std::filesystem;

TEST(InfluenceMasterRestart, AJobWhoseMasterRestartsIsAbortedWithTheReasonThenResumed) {
  test::TempDir dir("influence_master_restart");
  const test::ModelFixtureFiles files = test::writeModelFixture(dir.file("fixture"));
  auto master = test::startOwnMaster(120.0);
  ASSERT_TRUE(master) << "no master";
  ros::start();

  const std::string ns = "/influence_coordinator/";
  test::setTinyCoordinatorParams(ns);  // no_worker_timeout 120 s: only the fault ends a job
  const std::string output = dir.file("out/influence.json");
  const std::string journal = influenceJournalPath(output);
  // The first client lives in this block only: roscpp shares one registration per topic in a
  // process, so a second client beside it would never register its topics with the new master.
  {
    test::ChildGroup coordinator({COORDINATOR_BIN});
    // 12 chunks of one second: the job is still scoring when the master goes.
    test::ChildGroup worker({WORKER_BIN, "_work_dir:=" + dir.file("worker"), "_chunk_delay:=1.0",
                             "_heartbeat_rate:=10.0", "_poll_period:=0.2"});

    test::ScoreClient client(ns + "score_influence");
    ASSERT_TRUE(client.connect(120.0));
    client.send(test::tinyGoal(files, output));
    ASSERT_TRUE(test::waitForScoringStage(client, 120.0));
    // At least one shard journalled (the first line is the key), so the resume below has work kept.
    ASSERT_TRUE(test::waitUntil([&] { return test::fileLineCount(journal) >= 2; }, 120.0));

    ASSERT_TRUE(test::restartOwnMaster(master, 120.0)) << "the master did not restart";

    ASSERT_TRUE(client.wait(120.0)) << "the job neither finished nor reported the restart";
    EXPECT_EQ(client.state(), actionlib::SimpleClientGoalState::ABORTED);
    EXPECT_NE(
        client.result()->error.find("the ROS master at http://127.0.0.1:" + test::ownMasterPort() +
                                    " was restarted under this node (it no longer knows "
                                    "/influence_coordinator/request_shard"),
        std::string::npos)
        << client.result()->error;
    EXPECT_FALSE(fs::exists(output));
    // Both exit to be started again, registered with the new master: the worker because no
    // coordinator hears its heartbeats any more (before: it lived on, unheard, for ever).
    EXPECT_EQ(worker.waitExit(30.0), std::optional<int>(ftncfm_ros::kExitMasterRestarted));
    EXPECT_EQ(coordinator.waitExit(30.0), std::optional<int>(ftncfm_ros::kExitMasterRestarted));
  }

  // Started again under the new master, as respawn or a new launch does: the aborted job kept its
  // journal (only a cancel removes it), so the same goal resumes where the restart ended it.
  ASSERT_TRUE(fs::exists(journal)) << "the aborted job removed its journal";
  const size_t journalled = test::fileLineCount(journal) - 1;
  ASSERT_GE(journalled, 1u);
  test::setTinyCoordinatorParams(ns);  // the new master has none of the old one's parameters
  test::ChildGroup coordinator_again({COORDINATOR_BIN});
  test::ChildGroup worker_again({WORKER_BIN, "_work_dir:=" + dir.file("worker_again"),
                                 "_heartbeat_rate:=10.0", "_poll_period:=0.2"});
  test::ScoreClient client_again(ns + "score_influence");
  ASSERT_TRUE(client_again.connect(120.0));
  ASSERT_NE(client_again.run(test::tinyGoal(files, output), 120.0),
            actionlib::SimpleClientGoalState::LOST);
  ASSERT_TRUE(client_again.result()->success) << client_again.result()->error;
  const InfluenceResults saved = readInfluenceResults(output);
  EXPECT_EQ(test::scoresOf(saved), test::referenceScores(files));
  std::set<uint32_t> seen;
  for (const auto& row : saved.records) {
    EXPECT_TRUE(seen.insert(row.sample_index).second) << "sample scored twice";
  }
  size_t resumed = 0;
  for (const auto& shard : saved.shards) resumed += shard.attempts.empty() ? 1 : 0;
  EXPECT_GE(resumed, journalled);  // the journalled shards were not given out again
  EXPECT_FALSE(fs::exists(journal));
}

// The master killed and not started again: after no_worker_timeout without it the goal ends
// (ABORTED, the reason) instead of waiting for a master that may never come.
TEST(InfluenceMasterRestart, AJobWhoseMasterStaysAwayIsAbortedWithTheReason) {
  test::TempDir dir("influence_master_away");
  const test::ModelFixtureFiles files = test::writeModelFixture(dir.file("fixture"));
  auto master = test::startOwnMaster(120.0);
  ASSERT_TRUE(master) << "no master";
  ros::start();
  const std::string ns = "/influence_coordinator/";
  test::setTinyCoordinatorParams(ns);
  ros::param::set(ns + "no_worker_timeout", 3.0);  // also the limit for an unreachable master
  test::ChildGroup coordinator({COORDINATOR_BIN});
  test::ChildGroup worker({WORKER_BIN, "_work_dir:=" + dir.file("worker"), "_chunk_delay:=1.0",
                           "_heartbeat_rate:=10.0", "_poll_period:=0.2"});
  test::ScoreClient client(ns + "score_influence");
  ASSERT_TRUE(client.connect(120.0));
  const std::string output = dir.file("out/influence.json");
  client.send(test::tinyGoal(files, output));
  ASSERT_TRUE(test::waitForScoringStage(client, 120.0));

  master->kill();  // gone, and nothing starts it again

  ASSERT_TRUE(client.wait(120.0)) << "the job waited for ever for its master";
  EXPECT_EQ(client.state(), actionlib::SimpleClientGoalState::ABORTED);
  const std::string error = client.result()->error;
  EXPECT_NE(error.find("the ROS master at http://127.0.0.1:" + test::ownMasterPort() +
                       " has been unreachable for "),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("start the master again, then this node and its workers"), std::string::npos)
      << error;
  EXPECT_FALSE(fs::exists(output));
}

}  // namespace
}  // namespace ftncfm::influence

int main(int argc, char** argv) {
  return ftncfm::test::runOwnMasterTests(argc, argv, "test_influence_master_restart");
}
