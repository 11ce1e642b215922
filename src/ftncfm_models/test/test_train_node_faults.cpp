// Issue 15 item 6 for train_node. Killed (SIGKILL) in the middle of a TrainPolicy goal and launched
// again: The training state written every checkpoint_every steps survives the kill (it is written
// atomically); the relaunched node, given the same goal with resume_from that state, ends with the
// weights of an uninterrupted in-process run bit for bit: no step lost, none done twice. Under a
// file-size limit: the goal is ABORTED naming the file, the previous checkpoint and state whole.
// The tests run their own master and the node.
#include <ftncfm_msgs/TrainPolicyAction.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>

#include "ftncfm_core/test_support/file_bytes.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_models/policy_model.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "ftncfm_models/test_support/train_node_reference.h"
#include "ftncfm_models/training.h"
#include "ftncfm_ros/test_support/action_test_client.h"
#include "ftncfm_ros/test_support/own_master.h"

namespace ftncfm::models {
namespace {

namespace fs = std::filesystem;
using TrainClient = test::ActionTestClient<ftncfm_msgs::TrainPolicyAction>;

using ftncfm::test::fileBytes;

// Its own master with the rostest's parameters (a training state every 20 steps) and the fixture.
class TrainNodeFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    files_ = test::writeModelFixture(dir_.path().string());
    master_ = test::startOwnMaster(120.0);
    ASSERT_TRUE(master_) << "no master";
    ros::start();
    const std::string load = "rosparam load " + std::string(TRAIN_NODE_TEST_YAML) + " /train_node";
    ASSERT_EQ(std::system(load.c_str()), 0) << load;
    ros::param::set("/train_node/checkpoint_every", 20);
  }
  test::TempDir dir_{"train_node_faults", test::TempDir::kPerTest};
  test::ModelFixtureFiles files_;
  std::unique_ptr<test::ChildGroup> master_;
};

TEST_F(TrainNodeFaults, ARelaunchedNodeResumesToTheUninterruptedWeights) {
  constexpr uint32_t kSteps = 400;
  constexpr uint64_t kSeed = 7;
  const TrainingResult reference =
      train(test::tinyTwoTaskDataset(), test::trainNodeReferenceConfig(kSteps, kSeed));

  ftncfm_msgs::TrainPolicyGoal goal;
  goal.dataset_path = files_.dataset_path;
  goal.checkpoint_path = dir_.file("killed.ckpt");
  goal.seed = kSeed;
  goal.budget_steps = kSteps;
  const std::string state = goal.checkpoint_path + ".state";
  {
    test::ChildGroup node({TRAIN_NODE_BIN}, dir_.file("first_node.log"));
    TrainClient client("/train_node/train_policy");
    ASSERT_TRUE(client.connect(60.0));
    client.send(goal);
    // Killed past the state written at step 40, well before the end.
    ASSERT_TRUE(client.waitForProgress("training", 45, 120.0));
    ASSERT_FALSE(client.state().isDone()) << "the goal ended before the kill";
    node.kill();
  }
  ASSERT_TRUE(fs::exists(state)) << "no training state survived the kill";
  EXPECT_FALSE(fs::exists(goal.checkpoint_path)) << "a policy from a killed run";

  test::ChildGroup node({TRAIN_NODE_BIN}, dir_.file("second_node.log"));
  TrainClient client("/train_node/train_policy");
  ASSERT_TRUE(client.connect(60.0));
  goal.resume_from = state;
  goal.state_path = dir_.file("resumed.state");
  uint32_t first_step = 0;
  client.send(goal);
  ASSERT_TRUE(client.waitForFeedback(
      [&first_step](const auto& feedback) {
        for (const auto& f : feedback) {
          if (f.progress.stage == "training" && f.progress.done > 0) {
            first_step = f.progress.done;
            return true;
          }
        }
        return false;
      },
      120.0));
  ASSERT_TRUE(client.wait(120.0)) << "no result";
  ASSERT_EQ(client.state(), actionlib::SimpleClientGoalState::SUCCEEDED) << client.result()->error;
  EXPECT_GE(first_step, 40u) << "the relaunched node started over";
  EXPECT_EQ(client.result()->steps, kSteps);
  EXPECT_EQ(PolicyModel::load(goal.checkpoint_path).flatParameters(),
            reference.model.flatParameters());  // bit for bit
  EXPECT_EQ(client.result()->final_validation_loss, reference.final_val_loss);
}

// Past a file-size limit (the node under `prlimit --fsize`, half the previous checkpoint): the goal
// is ABORTED with the file and the reason, the previous checkpoint and state byte for byte.
TEST_F(TrainNodeFaults, AFileSizeLimitAbortsTheGoalAndKeepsThePreviousFiles) {
  ftncfm_msgs::TrainPolicyGoal goal;
  goal.dataset_path = files_.dataset_path;
  goal.checkpoint_path = dir_.file("limited.ckpt");
  goal.seed = 7;
  goal.budget_steps = 10;
  const std::string state = goal.checkpoint_path + ".state";
  {
    test::ChildGroup node({TRAIN_NODE_BIN}, dir_.file("free_node.log"));
    TrainClient client("/train_node/train_policy");
    ASSERT_TRUE(client.connect(60.0));
    ASSERT_EQ(client.run(goal, 120.0), actionlib::SimpleClientGoalState::SUCCEEDED)
        << client.result()->error;
  }
  const std::string checkpoint = fileBytes(goal.checkpoint_path);
  const std::string previous_state = fileBytes(state);
  ASSERT_FALSE(checkpoint.empty());
  ASSERT_FALSE(previous_state.empty());
  const std::string limit = "--fsize=" + std::to_string(checkpoint.size() / 2);
  test::ChildGroup node({"prlimit", limit, TRAIN_NODE_BIN}, dir_.file("limited_node.log"));
  TrainClient client("/train_node/train_policy");
  ASSERT_TRUE(client.connect(60.0));
  goal.seed = 8;  // other weights: a write that got through would show
  ASSERT_EQ(client.run(goal, 120.0), actionlib::SimpleClientGoalState::ABORTED)
      << client.state().toString() << ": " << client.result()->error;
  const std::string error = client.result()->error;
  EXPECT_NE(error.find("File too large"), std::string::npos) << error;
  EXPECT_NE(error.find(dir_.path().string()), std::string::npos) << "names no file: " << error;
  EXPECT_TRUE(fileBytes(goal.checkpoint_path) == checkpoint) << "the previous checkpoint changed";
  EXPECT_TRUE(fileBytes(state) == previous_state) << "the previous state changed";
  for (const auto& entry : fs::directory_iterator(dir_.path())) {
    EXPECT_EQ(entry.path().string().find(".tmp"), std::string::npos) << entry.path();
  }
  EXPECT_FALSE(node.waitExit(0.0)) << "the node died instead of reporting";
}

}  // namespace
}  // namespace ftncfm::models

int main(int argc, char** argv) {
  return ftncfm::test::runOwnMasterTests(argc, argv, "test_train_node_faults");
}
