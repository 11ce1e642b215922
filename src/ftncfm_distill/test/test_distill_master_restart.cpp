// Issue 15: the ROS master restarted under distill_node while its tasks are on distill workers.
// roscpp never registers again with a new master, so the workers could no longer find
// request_task / submit_task and the goal would wait for ever; the node ends it instead (ABORTED,
// the reason), and the client, whose action connection outlives the master, receives it. The test
// runs its own master, distill_node and one slow worker, and restarts the master mid-task.
#include <ftncfm_msgs/DistillAction.h>
#include <ftncfm_msgs/WorkerHeartbeat.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <atomic>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "ftncfm_core/subprocess.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "ftncfm_ros/master_watch.h"
#include "ftncfm_ros/test_support/action_test_client.h"
#include "ftncfm_ros/test_support/own_master.h"

namespace ftncfm::distill {
namespace {

namespace fs = std::filesystem;

TEST(DistillMasterRestart, AGoalWhoseMasterRestartsIsAbortedWithTheReason) {
  test::TempDir dir("distill_master_restart");
  const test::ModelFixtureFiles files = test::writeModelFixture(dir.file("fixture"));
  auto master = test::startOwnMaster(120.0);
  ASSERT_TRUE(master) << "no master";
  ros::start();
  // The node's parameters as distill_workers.test gives them.
  for (const std::string file : {"config/distill.yaml", "test/distill_node_test.yaml",
                                 "test/distill_workers_node_test.yaml"}) {
    const ProcessResult loaded = runProcess(
        {"rosparam", "load", std::string(DISTILL_PACKAGE_DIR) + "/" + file, "/distill_node"}, {},
        true);
    ASSERT_EQ(loaded.exit_code, 0) << file << ": " << loaded.output;
  }
  ros::param::set("/distill_node/no_worker_timeout", 120.0);  // the reason must be the restart
  test::ChildGroup node({DISTILL_NODE_BIN});
  // A second per iteration: the task is still running when the master goes.
  test::ChildGroup worker({DISTILL_WORKER_BIN, "_work_dir:=" + dir.file("worker"),
                           "_iteration_delay:=1.0", "_threads:=1", "_heartbeat_rate:=10.0",
                           "_poll_period:=0.2"});

  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);  // the heartbeat subscription
  spinner.start();
  std::atomic<bool> distilling{false};
  auto heartbeats = nh.subscribe<ftncfm_msgs::WorkerHeartbeat>(
      "/distill_node/heartbeats", 100, [&](const ftncfm_msgs::WorkerHeartbeat::ConstPtr& m) {
        if (m->state == ftncfm_msgs::WorkerHeartbeat::DISTILLING) distilling = true;
      });
  test::ActionTestClient<ftncfm_msgs::DistillAction> client("/distill_node/distill");
  ASSERT_TRUE(client.connect(120.0));
  ftncfm_msgs::DistillGoal goal;
  goal.dataset_path = files.dataset_path;
  goal.guide_path = files.model_path;
  goal.method = "uniform_ncfm";
  goal.data_ratio = 0.2;
  goal.iterations = 12;
  goal.seed = 5;
  goal.output_dir = dir.file("out");
  client.send(goal);
  ASSERT_TRUE(test::waitUntil([&] { return distilling.load(); }, 120.0)) << "no task started";

  ASSERT_TRUE(test::restartOwnMaster(master, 120.0)) << "the master did not restart";

  ASSERT_TRUE(client.wait(120.0)) << "the goal neither finished nor reported the restart";
  EXPECT_EQ(client.state(), actionlib::SimpleClientGoalState::ABORTED);
  EXPECT_NE(
      client.result()->error.find("the ROS master at http://127.0.0.1:" + test::ownMasterPort() +
                                  " was restarted under this node (it no longer knows "
                                  "/distill_node/request_task"),
      std::string::npos)
      << client.result()->error;
  EXPECT_FALSE(fs::exists(dir.file("out/coreset.bag")));
  // Both exit to be started again, registered with the new master: the worker because no
  // coordinator hears its heartbeats any more (before: it lived on, unheard, for ever).
  EXPECT_EQ(worker.waitExit(30.0), std::optional<int>(ftncfm_ros::kExitMasterRestarted));
  EXPECT_EQ(node.waitExit(30.0), std::optional<int>(ftncfm_ros::kExitMasterRestarted));
}

}  // namespace
}  // namespace ftncfm::distill

int main(int argc, char** argv) {
  return ftncfm::test::runOwnMasterTests(argc, argv, "test_distill_master_restart");
}
