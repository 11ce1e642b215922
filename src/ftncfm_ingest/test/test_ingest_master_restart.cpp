// Issue 15: the ROS master restarted under an idle ingest_node (serving IngestBags, no goal).
// roscpp never registers again with a new master, so the node would be out of reach for good
// while its process lives (respawn never notices). Every JobActionServer node now notices (an
// IdleMasterWatch), logs why naming the master, and exits with kExitMasterRestarted. The test
// runs its own master and the node, restarts the master and waits for the node to exit. A master
// that is only away (stopped, then continued: a network that drops and comes back) must not end
// the node: it is waited for.
#include <ftncfm_msgs/IngestBagsAction.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <ros/service.h>
#include <signal.h>

#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "ftncfm_core/test_support/file_bytes.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_ros/master_watch.h"
#include "ftncfm_ros/test_support/action_test_client.h"
#include "ftncfm_ros/test_support/own_master.h"

namespace ftncfm::ingest {
namespace {

using ftncfm::test::fileBytes;

// Its own master and an idle ingest_node serving IngestBags, its action connected (its parameters
// read from the first master): what the master does next is the only thing that changes.
class IngestMasterRestart : public ::testing::Test {
 protected:
  void SetUp() override {
    master_ = test::startOwnMaster(120.0);
    ASSERT_TRUE(master_) << "no master";
    ros::start();
    node_ = std::make_unique<test::ChildGroup>(
        std::vector<std::string>{INGEST_NODE_BIN, "__name:=ingest_node", "_serve_action:=true"},
        log_);
    client_ = std::make_unique<test::ActionTestClient<ftncfm_msgs::IngestBagsAction>>(
        "/ingest_node/ingest_bags");
    ASSERT_TRUE(client_->connect(120.0)) << "ingest_node did not come up: " << fileBytes(log_);
  }

  // Restarts the master and expects the node to exit with kExitMasterRestarted; its log.
  std::string restartAndExpectExit() {
    EXPECT_TRUE(test::restartOwnMaster(master_, 120.0)) << "the master did not restart";
    const auto status = node_->waitExit(120.0);
    EXPECT_TRUE(status) << "the node still runs after the restart: " << fileBytes(log_);
    if (status) {
      EXPECT_EQ(*status, ftncfm_ros::kExitMasterRestarted) << fileBytes(log_);
    }
    return fileBytes(log_);
  }

  test::TempDir dir_{"ingest_master_restart", test::TempDir::kPerTest};
  const std::string log_ = dir_.file("ingest_node.log");
  std::unique_ptr<test::ChildGroup> master_, node_;
  std::unique_ptr<test::ActionTestClient<ftncfm_msgs::IngestBagsAction>> client_;
};

TEST_F(IngestMasterRestart, AnIdleNodeWhoseMasterRestartsExitsNonZeroSayingWhy) {
  EXPECT_FALSE(node_->waitExit(0.0)) << "it exited before the restart: " << fileBytes(log_);
  const std::string output = restartAndExpectExit();
  EXPECT_NE(output.find("the ROS master at http://127.0.0.1:" + test::ownMasterPort() +
                        " was restarted under this node"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("nothing can reach its action /ingest_node/ingest_bags"), std::string::npos)
      << output;
  EXPECT_NE(output.find("respawn=\"true\""), std::string::npos) << output;
}

TEST_F(IngestMasterRestart, AnIdleNodeWaitsForAMasterThatIsOnlyAway) {
  // Stopped for three of the watch's one-second looks: its look-up gets no answer while the
  // master is away. The node must neither exit nor decide that the master was restarted.
  master_->signal(SIGSTOP);
  EXPECT_FALSE(node_->waitExit(3.0)) << "it exited while the master was away: " << fileBytes(log_);
  master_->signal(SIGCONT);
  ASSERT_TRUE(test::waitUntil([] { return ros::master::check(); }, 120.0)) << "master not back";
  EXPECT_FALSE(node_->waitExit(0.0)) << "it exited when the master came back: " << fileBytes(log_);
  // Still registered with the master that came back (its look-up of the node's own service).
  EXPECT_TRUE(ros::service::exists("/ingest_node/get_loggers", false));
  EXPECT_EQ(fileBytes(log_).find("was restarted under this node"), std::string::npos)
      << fileBytes(log_);
  // And its watch still works: a real restart afterwards ends it as in the test above.
  restartAndExpectExit();
}

}  // namespace
}  // namespace ftncfm::ingest

int main(int argc, char** argv) {
  return ftncfm::test::runOwnMasterTests(argc, argv, "test_ingest_master_restart");
}
