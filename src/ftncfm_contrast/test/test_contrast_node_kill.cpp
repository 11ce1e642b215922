// Issue 15 item 6 for contrast_node: killed with SIGKILL in the middle of a RefineWeights goal and
// launched again. The killed node wrote no output, only its journal (one line per finished elite,
// flushed); the relaunched node given the same goal resumes from that journal and writes the
// records an uninterrupted goal writes, bit for bit, each elite once. The test runs its own master
// and the node (twice).
#include <ftncfm_msgs/RefineWeightsAction.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "contrast_fixture.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_influence/influence_results.h"
#include "ftncfm_ros/test_support/action_test_client.h"
#include "ftncfm_ros/test_support/own_master.h"

namespace ftncfm::contrast {
namespace {

namespace fs = std::filesystem;
using Client = ftncfm::test::ActionTestClient<ftncfm_msgs::RefineWeightsAction>;

size_t linesOf(const std::string& path) {
  std::ifstream in(path);
  size_t lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  return lines;
}

TEST(ContrastNodeKill, ARelaunchedNodeResumesFromItsJournalToTheSameRecords) {
  ftncfm::test::TempDir dir("contrast_node_kill");
  const test::ContrastFixture fixture = test::writeContrastFixture(dir.path());
  ASSERT_GE(fixture.elites, 4u);

  auto master = ftncfm::test::startOwnMaster(120.0);
  ASSERT_TRUE(master) << "no master";
  ros::start();
  // contrast.test's parameters: the YAML of record, the fixture's files, small renders, a seed.
  const std::string load = "rosparam load " + std::string(CONTRAST_YAML) + " /contrast_node";
  ASSERT_EQ(std::system(load.c_str()), 0) << load;
  ros::param::set("/contrast_node/dataset_path", fixture.dataset_path);
  ros::param::set("/contrast_node/model_path", fixture.model_path);
  ros::param::set("/contrast_node/render_width", 64);
  ros::param::set("/contrast_node/render_height", 64);
  ros::param::set("/contrast_node/seed", 3);

  ftncfm_msgs::RefineWeightsGoal goal;
  goal.influence_path = fixture.influence_path;
  goal.output_path = dir.file("killed/refined.json");
  const std::string journal = goal.output_path + ".journal";
  {
    ftncfm::test::ChildGroup node({CONTRAST_NODE_BIN}, dir.file("first_node.log"));
    Client client("/contrast_node/refine_weights");
    ASSERT_TRUE(client.connect(120.0));
    client.send(goal);
    ASSERT_TRUE(client.waitForProgress("counterexamples", 2, 240.0));
    ASSERT_FALSE(client.state().isDone()) << "the goal ended before the kill";
    node.kill();
  }
  EXPECT_FALSE(fs::exists(goal.output_path)) << "an output from a killed run";
  ASSERT_TRUE(fs::exists(journal));
  const size_t journalled = linesOf(journal);
  EXPECT_GE(journalled, 2u) << "the journal lost finished elites";  // its key line and elites
  EXPECT_LT(journalled, fixture.elites + 1) << "every elite was done before the kill";

  ftncfm::test::ChildGroup node({CONTRAST_NODE_BIN}, dir.file("second_node.log"));
  Client client("/contrast_node/refine_weights");
  ASSERT_TRUE(client.connect(120.0));
  ftncfm_msgs::RefineWeightsGoal whole = goal;
  whole.output_path = dir.file("whole/refined.json");
  ASSERT_EQ(client.run(whole, 240.0), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client.result()->error;
  ASSERT_EQ(client.run(goal, 240.0), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client.result()->error;
  EXPECT_EQ(client.result()->elites, fixture.elites);
  EXPECT_FALSE(fs::exists(journal)) << "the journal outlived the complete output";
  const auto resumed = influence::readInfluenceResults(goal.output_path);
  const auto uninterrupted = influence::readInfluenceResults(whole.output_path);
  ASSERT_EQ(resumed.records.size(), uninterrupted.records.size());
  for (size_t r = 0; r < resumed.records.size(); ++r) {
    EXPECT_EQ(resumed.records[r].score_contrast, uninterrupted.records[r].score_contrast) << r;
    EXPECT_EQ(resumed.records[r].refined_weight, uninterrupted.records[r].refined_weight) << r;
    EXPECT_EQ(resumed.records[r].counterexample_template,
              uninterrupted.records[r].counterexample_template)
        << r;
  }
  // It did resume (the records alone would be the same from scratch): the node says how many.
  node.signal(SIGINT);
  ASSERT_TRUE(node.waitExit(60.0)) << "the node did not stop on SIGINT";
  std::ifstream log(dir.file("second_node.log"));
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("contrast_node: resumed: " + std::to_string(journalled - 1) + " of " +
                      std::to_string(fixture.elites) + " elites"),
            std::string::npos)
      << text;
}

}  // namespace
}  // namespace ftncfm::contrast

int main(int argc, char** argv) {
  return ftncfm::test::runOwnMasterTests(argc, argv, "test_contrast_node_kill");
}
