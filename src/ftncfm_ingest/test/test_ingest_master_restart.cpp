// Issue 15: the ROS master restarted under an idle ingest_node (serving IngestBags, no goal).
// roscpp never registers again with a new master, so the node would be out of reach for good
// while its process lives (respawn never notices). Every JobActionServer node now notices (an
// IdleMasterWatch), logs why naming the master, and exits with kExitMasterRestarted. The test
// runs its own master and the node, restarts the master and waits for the node to exit.
#include <ftncfm_msgs/IngestBagsAction.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <fstream>
#include <sstream>
#include <string>

#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_ros/master_watch.h"
#include "ftncfm_ros/test_support/action_test_client.h"
#include "ftncfm_ros/test_support/own_master.h"

namespace ftncfm::ingest {
namespace {

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(IngestMasterRestart, AnIdleNodeWhoseMasterRestartsExitsNonZeroSayingWhy) {
  test::TempDir dir("ingest_master_restart");
  auto master = test::startOwnMaster(120.0);
  ASSERT_TRUE(master) << "no master";
  ros::start();
  const std::string log = dir.file("ingest_node.log");
  test::ChildGroup node({INGEST_NODE_BIN, "__name:=ingest_node", "_serve_action:=true"}, log);
  // Up and idle (its action server started, its parameters read from the first master): the
  // restart must be the only thing that changes.
  test::ActionTestClient<ftncfm_msgs::IngestBagsAction> client("/ingest_node/ingest_bags");
  ASSERT_TRUE(client.connect(120.0)) << "ingest_node did not come up: " << readFile(log);
  EXPECT_FALSE(node.waitExit(0.0)) << "it exited before the restart: " << readFile(log);

  ASSERT_TRUE(test::restartOwnMaster(master, 120.0)) << "the master did not restart";

  const auto status = node.waitExit(120.0);
  ASSERT_TRUE(status) << "the node still runs after the restart: " << readFile(log);
  EXPECT_EQ(*status, ftncfm_ros::kExitMasterRestarted) << readFile(log);
  const std::string output = readFile(log);
  EXPECT_NE(output.find("the ROS master at http://127.0.0.1:" + test::ownMasterPort() +
                        " was restarted under this node"),
            std::string::npos)
      << output;
  EXPECT_NE(output.find("nothing can reach its action /ingest_node/ingest_bags"), std::string::npos)
      << output;
  EXPECT_NE(output.find("respawn=\"true\""), std::string::npos) << output;
}

}  // namespace
}  // namespace ftncfm::ingest

int main(int argc, char** argv) {
  return ftncfm::test::runOwnMasterTests(argc, argv, "test_ingest_master_restart");
}
