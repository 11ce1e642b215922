// Issue 15 item 6: train_node killed (SIGKILL) in the middle of a TrainPolicy goal and launched
// again. The training state written every checkpoint_every steps survives the kill (it is written
// atomically); the relaunched node, given the same goal with resume_from that state, ends with the
// weights of an uninterrupted in-process run bit for bit: no step lost, none done twice. The
// test runs its own master and the node (twice).
#include <ftncfm_msgs/TrainPolicyAction.h>

#include <cstdlib>
#include <filesystem>
#include <string>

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

TEST(TrainNodeKill, ARelaunchedNodeResumesToTheUninterruptedWeights) {
  constexpr uint32_t kSteps = 400;
  constexpr uint64_t kSeed = 7;
  test::TempDir dir("train_node_kill");
  const test::ModelFixtureFiles files = test::writeModelFixture(dir.path().string());
  const TrainingResult reference =
      train(test::tinyTwoTaskDataset(), test::trainNodeReferenceConfig(kSteps, kSeed));

  auto master = test::startOwnMaster(120.0);
  ASSERT_TRUE(master) << "no master";
  ros::start();
  // The node's parameters: the rostest's YAML, with a training state every 20 steps.
  const std::string load = "rosparam load " + std::string(TRAIN_NODE_TEST_YAML) + " /train_node";
  ASSERT_EQ(std::system(load.c_str()), 0) << load;
  ros::param::set("/train_node/checkpoint_every", 20);

  ftncfm_msgs::TrainPolicyGoal goal;
  goal.dataset_path = files.dataset_path;
  goal.checkpoint_path = dir.file("killed.ckpt");
  goal.seed = kSeed;
  goal.budget_steps = kSteps;
  const std::string state = goal.checkpoint_path + ".state";
  {
    test::ChildGroup node({TRAIN_NODE_BIN}, dir.file("first_node.log"));
    TrainClient client("/train_node/train_policy");
    ASSERT_TRUE(client.connect(60.0));
    client.send(goal);
    // Killed past the state written at step 40, well before the end.
    ASSERT_TRUE(client.waitForFeedback(
        [](const auto& feedback) {
          for (const auto& f : feedback) {
            if (f.progress.stage == "training" && f.progress.done >= 45) return true;
          }
          return false;
        },
        120.0));
    ASSERT_FALSE(client.state().isDone()) << "the goal ended before the kill";
    node.kill();
  }
  ASSERT_TRUE(fs::exists(state)) << "no training state survived the kill";
  EXPECT_FALSE(fs::exists(goal.checkpoint_path)) << "a policy from a killed run";

  test::ChildGroup node({TRAIN_NODE_BIN}, dir.file("second_node.log"));
  TrainClient client("/train_node/train_policy");
  ASSERT_TRUE(client.connect(60.0));
  goal.resume_from = state;
  goal.state_path = dir.file("resumed.state");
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

}  // namespace
}  // namespace ftncfm::models

int main(int argc, char** argv) {
  return ftncfm::test::runOwnMasterTests(argc, argv, "test_train_node_kill");
}
