// train_node end to end against the library's train() in this process: the same weights bit for
// bit, for a plain run, a cancelled-then-resumed run and a subset; stamped progress; errors.
#include <ftncfm_msgs/TrainPolicyAction.h>
#include <ftncfm_msgs/TrainingProgress.h>

#include <cmath>
#include <mutex>

#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_models/policy_model.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "ftncfm_models/test_support/train_node_reference.h"
#include "ftncfm_models/training.h"
#include "ftncfm_ros/conversions.h"
#include "ftncfm_ros/test_support/action_test_client.h"

namespace ftncfm::models {
namespace {

namespace fs = std::filesystem;
using TrainClient = test::ActionTestClient<ftncfm_msgs::TrainPolicyAction>;

constexpr uint64_t kSeed = 7;

TrainingConfig referenceConfig(int64_t budget_steps) {
  return test::trainNodeReferenceConfig(budget_steps, kSeed);
}

class TrainNodeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = test::scratchDir("train_node");
    files_ = test::writeModelFixture(dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    progress_sub_ = nh_.subscribe<ftncfm_msgs::TrainingProgress>(
        "/train_node/training_progress", 1000,
        [this](const ftncfm_msgs::TrainingProgress::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(mutex_);
          progress_.push_back(*msg);
          if (cancel_at_ > 0 && msg->step >= cancel_at_ && client_ != nullptr) {
            client_->client().cancelGoal();
            cancel_at_ = 0;
          }
        });
    client_ = std::make_unique<TrainClient>("/train_node/train_policy");
    ASSERT_TRUE(client_->connect(30.0));
    ASSERT_TRUE(test::waitUntil([this] { return progress_sub_.getNumPublishers() > 0; }, 10.0));
    // The subscriber counts a publisher before the node has accepted the connection, so a
    // message sent then is lost: one-step warm-up runs until one of their messages arrives.
    ASSERT_TRUE(test::waitUntil(
        [this] {
          if (!progressOf("warm_up").empty()) return true;
          auto g = goal("warm_up", 1);
          g.state_path = dir_ + "/warm_up.state";
          EXPECT_EQ(client_->run(g, 30.0), actionlib::SimpleClientGoalState::SUCCEEDED);
          return test::waitUntil([this] { return !progressOf("warm_up").empty(); }, 1.0);
        },
        30.0));
  }

  // Waits until run `run_name` has published its report of step `step`.
  bool waitForStep(const std::string& run_name, uint32_t step) {
    return test::waitUntil(
        [&] {
          const auto runs = progressOf(run_name);
          return !runs.empty() && runs.back().step >= step;
        },
        10.0);
  }

  ftncfm_msgs::TrainPolicyGoal goal(const std::string& name, uint32_t budget_steps) const {
    ftncfm_msgs::TrainPolicyGoal g;
    g.dataset_path = files_.dataset_path;
    g.checkpoint_path = dir_ + "/" + name + ".ckpt";
    g.seed = kSeed;
    g.budget_steps = budget_steps;
    return g;
  }

  actionlib::SimpleClientGoalState runGoal(const ftncfm_msgs::TrainPolicyGoal& g,
                                           double timeout = 60.0) {
    const auto state = client_->run(g, timeout);
    EXPECT_NE(state, actionlib::SimpleClientGoalState::LOST)
        << "no result within " << timeout << " s";
    return state;
  }

  std::vector<ftncfm_msgs::TrainingProgress> progressOf(const std::string& run_name) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::vector<ftncfm_msgs::TrainingProgress> runs;
    for (const auto& p : progress_) {
      if (p.run_name == run_name) runs.push_back(p);
    }
    return runs;
  }

  void cancelAtStep(uint32_t step) {
    std::lock_guard<std::mutex> lock(mutex_);
    cancel_at_ = step;
  }

  static std::string dir_;
  static test::ModelFixtureFiles files_;
  ros::NodeHandle nh_;
  std::mutex mutex_;
  std::vector<ftncfm_msgs::TrainingProgress> progress_;
  uint32_t cancel_at_ = 0;
  std::unique_ptr<TrainClient> client_;
  ros::Subscriber progress_sub_;
};

std::string TrainNodeTest::dir_;
test::ModelFixtureFiles TrainNodeTest::files_;

TEST_F(TrainNodeTest, PublishesProgressAndTrainsTheLibrarysWeights) {
  const auto g = goal("plain", 40);
  ASSERT_EQ(runGoal(g), actionlib::SimpleClientGoalState::SUCCEEDED) << client_->result()->error;
  const auto result = client_->result();
  EXPECT_TRUE(result->success);
  EXPECT_EQ(result->steps, 40u);
  EXPECT_EQ(result->stop_reason, "budget");
  EXPECT_EQ(result->checkpoint_path, g.checkpoint_path);
  EXPECT_EQ(result->state_path, g.checkpoint_path + ".state");
  EXPECT_TRUE(fs::exists(result->state_path));

  const Dataset data = test::tinyTwoTaskDataset();
  const TrainingResult reference = train(data, referenceConfig(40));
  const PolicyModel trained = PolicyModel::load(g.checkpoint_path);
  const ModelConfig& expected = test::tinyModelConfig(test::kFixtureModelWidth);
  EXPECT_EQ(trained.config().image_width, expected.image_width)
      << "test/train_node_test.yaml must mirror test::tinyModelConfig(test::kFixtureModelWidth)";
  EXPECT_EQ(trained.config().cnn_channels, expected.cnn_channels);
  EXPECT_EQ(trained.config().d_model, expected.d_model);
  EXPECT_EQ(trained.config().image_encoder, expected.image_encoder);
  EXPECT_EQ(trained.flatParameters(), reference.model.flatParameters());  // bit for bit
  EXPECT_EQ(result->final_validation_loss, reference.final_val_loss);
  EXPECT_EQ(result->best_validation_loss, reference.best_val_loss);
  EXPECT_EQ(result->train_samples, data.train_indices.size());

  ASSERT_TRUE(waitForStep("plain", 40));      // the last messages may trail the result
  const auto progress = progressOf("plain");  // run name = the checkpoint's stem
  ASSERT_EQ(progress.size(), 8u);             // every log_every = 5 steps
  for (size_t i = 0; i < progress.size(); ++i) {
    EXPECT_EQ(progress[i].step, 5 * (i + 1));
    EXPECT_EQ(progress[i].total_steps, 40u);
    EXPECT_TRUE(std::isfinite(progress[i].train_loss)) << i;
    EXPECT_GT(progress[i].train_loss, 0.0f);
    EXPECT_FLOAT_EQ(progress[i].learning_rate, 1e-4f);
    EXPECT_GT(progress[i].samples_per_second, 0.0f);
    EXPECT_FALSE(progress[i].header.stamp.isZero());
    if (i > 0) {
      EXPECT_GE(progress[i].header.stamp, progress[i - 1].header.stamp);
    }
    // Validation every 10 steps; NaN before the first one, the last value after it.
    EXPECT_EQ(std::isfinite(progress[i].validation_loss), progress[i].step >= 10) << i;
  }
  EXPECT_FLOAT_EQ(progress.back().validation_loss, static_cast<float>(reference.final_val_loss));
}

TEST_F(TrainNodeTest, CancelThenResumeGivesTheUninterruptedWeights) {
  constexpr uint32_t kSteps = 400;
  auto g = goal("interrupted", kSteps);
  cancelAtStep(10);
  ASSERT_EQ(runGoal(g), actionlib::SimpleClientGoalState::PREEMPTED)
      << "the run ended before the cancel arrived: " << client_->state().toString();
  EXPECT_EQ(client_->result()->error, "cancelled");
  EXPECT_FALSE(fs::exists(g.checkpoint_path));  // no policy from a cancelled run
  const std::string state = g.checkpoint_path + ".state";
  ASSERT_TRUE(fs::exists(state));
  const uint32_t cancelled_after = progressOf("interrupted").back().step;
  EXPECT_LT(cancelled_after, kSteps);

  g.resume_from = state;
  g.state_path = dir_ + "/resumed.state";
  g.run_name = "resumed";
  ASSERT_EQ(runGoal(g), actionlib::SimpleClientGoalState::SUCCEEDED) << client_->result()->error;
  EXPECT_EQ(client_->result()->steps, kSteps);
  const TrainingResult reference = train(test::tinyTwoTaskDataset(), referenceConfig(kSteps));
  EXPECT_EQ(PolicyModel::load(g.checkpoint_path).flatParameters(),
            reference.model.flatParameters());
  EXPECT_EQ(client_->result()->final_validation_loss, reference.final_val_loss);
  ASSERT_TRUE(waitForStep("resumed", kSteps));
  const auto resumed = progressOf("resumed");
  ASSERT_FALSE(resumed.empty());
  EXPECT_GT(resumed.front().step, cancelled_after) << "the resumed run started over";
  EXPECT_EQ(resumed.back().step, kSteps);
}

TEST_F(TrainNodeTest, SubsetByIdsIsTheLibrarysSubsetRun) {
  const Dataset data = test::tinyTwoTaskDataset();
  auto g = goal("subset", 10);
  TrainingSet set = TrainingSet::split(data);
  set.train_indices = {data.train_indices[0], data.train_indices[4], data.train_indices[9],
                       data.train_indices[20]};
  for (size_t i : set.train_indices) g.subset_ids.push_back(ftncfm_ros::toRos(data.samples[i].id));
  ASSERT_EQ(runGoal(g), actionlib::SimpleClientGoalState::SUCCEEDED) << client_->result()->error;
  EXPECT_EQ(client_->result()->train_samples, 4u);
  EXPECT_EQ(PolicyModel::load(g.checkpoint_path).flatParameters(),
            train(set, referenceConfig(10)).model.flatParameters());
}

TEST_F(TrainNodeTest, BadGoalsAbortWithTheError) {
  auto g = goal("missing", 10);
  g.dataset_path = dir_ + "/missing.ftncfmds";
  ASSERT_EQ(runGoal(g), actionlib::SimpleClientGoalState::ABORTED);
  EXPECT_FALSE(client_->result()->success);
  EXPECT_NE(client_->result()->error.find("missing.ftncfmds"), std::string::npos)
      << client_->result()->error;

  g = goal("validation_subset", 10);
  g.subset_indices = {static_cast<uint32_t>(test::tinyTwoTaskDataset().validation_indices[0])};
  ASSERT_EQ(runGoal(g), actionlib::SimpleClientGoalState::ABORTED);
  EXPECT_NE(client_->result()->error.find("validation split"), std::string::npos)
      << client_->result()->error;
}

}  // namespace
}  // namespace ftncfm::models

int main(int argc, char** argv) {
  return ftncfm::test::runNodeTests(argc, argv, "test_train_node");
}
