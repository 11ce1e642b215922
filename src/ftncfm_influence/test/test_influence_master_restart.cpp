// Issue 15: the ROS master restarted under a running stage-1 job. roscpp never registers again
// with a new master, so the workers can no longer find request_shard / submit_shard and the job
// would wait for ever; the coordinator ends the goal instead (ABORTED, the reason), and the client,
// whose action connection outlives the master, receives it. The test runs its own master (on a
// port of its own), the coordinator and one slow worker, and restarts the master mid-scoring.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "ftncfm_ros/master_watch.h"
#include "ftncfm_ros/test_support/own_master.h"
#include "influence_node_client.h"

namespace ftncfm::influence {
namespace {

namespace fs = std::filesystem;

TEST(InfluenceMasterRestart, AJobWhoseMasterRestartsIsAbortedWithTheReason) {
  test::TempDir dir("influence_master_restart");
  const test::ModelFixtureFiles files = test::writeModelFixture(dir.file("fixture"));
  auto master = test::startOwnMaster(120.0);
  ASSERT_TRUE(master) << "no master";
  ros::start();

  const std::string ns = "/influence_coordinator/";
  test::setTinyCoordinatorParams(ns);  // no_worker_timeout 120 s: only the fault ends a job
  test::ChildGroup coordinator({COORDINATOR_BIN});
  // 12 chunks of one second: the job is still scoring when the master goes.
  test::ChildGroup worker({WORKER_BIN, "_work_dir:=" + dir.file("worker"), "_chunk_delay:=1.0",
                           "_heartbeat_rate:=10.0", "_poll_period:=0.2"});

  test::ScoreClient client(ns + "score_influence");
  ASSERT_TRUE(client.connect(120.0));
  const std::string output = dir.file("out/influence.json");
  client.send(test::tinyGoal(files, output));
  ASSERT_TRUE(client.waitForFeedback(
      [](const auto& feedback) {
        for (const auto& f : feedback) {
          if (f.progress.stage == "scoring") return true;
        }
        return false;
      },
      120.0));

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

}  // namespace
}  // namespace ftncfm::influence

int main(int argc, char** argv) {
  return ftncfm::test::runOwnMasterTests(argc, argv, "test_influence_master_restart");
}
