// distill_node through its action, topics and parameters (distill_node.test).
#include <ftncfm_msgs/DistillAction.h>
#include <ftncfm_msgs/DistillProgress.h>
#include <ftncfm_msgs/InfluenceRecordArray.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_distill/distill_node.h"
#include "ftncfm_influence/influence_results.h"
#include "ftncfm_influence/record_conversions.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "ftncfm_ros/test_support/action_test_client.h"
#include "weights_fixture.h"

namespace ftncfm::distill {
namespace {

namespace fs = std::filesystem;
using State = actionlib::SimpleClientGoalState;
using Client = ftncfm::test::ActionTestClient<ftncfm_msgs::DistillAction>;

nlohmann::json readJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

class DistillNodeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ftncfm::test::TempDir("distill_node");
    files_ = ftncfm::test::writeModelFixture(dir_->str());
    const Dataset data = loadDatasetCache(files_.dataset_path);
    weights_ = dir_->file("influence.json");
    test::writeWeightsFile(weights_, data, datasetId(data), test::testScore);
  }
  static void TearDownTestSuite() { delete dir_; }

  void SetUp() override { ASSERT_TRUE(client_.connect(30.0)) << "no distill_node action server"; }

  ftncfm_msgs::DistillGoal goal(const std::string& out_name) const {
    ftncfm_msgs::DistillGoal g;
    g.dataset_path = files_.dataset_path;
    g.guide_path = files_.model_path;
    g.weights_path = weights_;
    g.method = "ftncfm";
    g.data_ratio = 0.2;
    g.iterations = 12;
    g.seed = 5;
    g.output_dir = dir_->file(out_name);
    return g;
  }

  static ftncfm::test::TempDir* dir_;
  static ftncfm::test::ModelFixtureFiles files_;
  static std::string weights_;
  ros::NodeHandle nh_;
  Client client_{"/distill_node/distill"};
};

ftncfm::test::TempDir* DistillNodeTest::dir_ = nullptr;
ftncfm::test::ModelFixtureFiles DistillNodeTest::files_;
std::string DistillNodeTest::weights_;

TEST_F(DistillNodeTest, GoalGivesTheCoresetWithMonotoneFeedbackAndTheProgressTopic) {
  std::mutex mutex;
  std::vector<ftncfm_msgs::DistillProgress> progress;
  const ros::Subscriber sub = nh_.subscribe<ftncfm_msgs::DistillProgress>(
      "/distill_node/distill_progress", 100, [&](const ftncfm_msgs::DistillProgress::ConstPtr& m) {
        std::lock_guard<std::mutex> lock(mutex);
        progress.push_back(*m);
      });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
  while (sub.getNumPublishers() == 0 && ros::WallTime::now() < deadline) {
    ros::WallDuration(0.01).sleep();
  }
  ASSERT_GT(sub.getNumPublishers(), 0u);

  const auto g = goal("run");
  ASSERT_EQ(client_.run(g, 120.0), State::SUCCEEDED) << client_.result()->error;
  const auto result = client_.result();
  EXPECT_TRUE(result->success);
  EXPECT_EQ(result->synthetic_samples, 7u);  // round(0.2 * 36), split 4 + 3
  EXPECT_EQ(result->budgets, (std::vector<uint32_t>{4, 3}));
  EXPECT_EQ(result->status, "iteration_cap");
  EXPECT_EQ(result->iterations, 12u);
  EXPECT_TRUE(fs::exists(result->output_bag));
  EXPECT_EQ(readJson(result->manifest_path).at("method"), "ftncfm");
  EXPECT_EQ(result->weights_path, weights_);

  // Feedback: the stages in order, and within "distill" the iteration count never goes back.
  ASSERT_TRUE(client_.waitForFeedback(
      [](const auto& f) { return !f.empty() && f.back().progress.stage == "export"; }, 10.0));
  const auto feedback = client_.feedback();
  uint64_t last = 0;
  bool saw_distill = false;
  for (const auto& f : feedback) {
    if (f.progress.stage != "distill") continue;
    saw_distill = true;
    EXPECT_GE(f.progress.done, last);
    EXPECT_EQ(f.progress.total, 12u);
    last = f.progress.done;
  }
  EXPECT_TRUE(saw_distill);
  // Every iteration on the topic, stamped, with the loss and psi's statistics.
  const ros::WallTime until = ros::WallTime::now() + ros::WallDuration(10.0);
  for (;;) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!progress.empty() && progress.back().iteration == 12) break;
    }
    ASSERT_LT(ros::WallTime::now(), until) << "the last iteration never reached the topic";
    ros::WallDuration(0.01).sleep();
  }
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(progress.size(), 12u);
  for (size_t i = 0; i < progress.size(); ++i) {
    EXPECT_EQ(progress[i].iteration, i + 1);
    EXPECT_EQ(progress[i].run_name, "run");
    EXPECT_FALSE(progress[i].header.stamp.isZero());
    EXPECT_TRUE(std::isfinite(progress[i].loss));
    EXPECT_GT(progress[i].frequency_norm_mean, 0.0);
  }
}

TEST_F(DistillNodeTest, WeightsFromTheTopicAloneGiveTheSameCoreset) {
  // The array the coordinator would publish for the fixture's weights file.
  const nlohmann::json file = readJson(weights_);
  ftncfm_msgs::InfluenceRecordArray array;
  array.header.stamp = ros::Time::now();
  array.dataset_id = file.at("dataset_id").get<std::string>();
  array.model_id = file.at("model_id").get<std::string>();
  for (const auto& r : file.at("records")) {
    influence::InfluenceRow row;
    row.id = SampleId::parse(r.at("id").get<std::string>());
    row.task = r.at("task").get<std::string>();
    row.base_score = r.at("base_score").get<double>();
    row.refined_weight = r.at("refined_weight").get<double>();
    array.records.push_back(influence::toRos(row));
  }
  const ros::Publisher pub =
      nh_.advertise<ftncfm_msgs::InfluenceRecordArray>("/test_influence_records", 1, true);
  pub.publish(array);

  auto from_file = goal("from_file");
  ASSERT_EQ(client_.run(from_file, 120.0), State::SUCCEEDED) << client_.result()->error;
  const std::string file_manifest = client_.result()->manifest_path;

  auto from_topic = goal("from_topic");
  from_topic.weights_path.clear();
  from_topic.use_weights_topic = true;
  ASSERT_EQ(client_.run(from_topic, 120.0), State::SUCCEEDED) << client_.result()->error;
  const auto result = client_.result();
  const std::string copy = (fs::path(from_topic.output_dir) / kTopicWeightsFile).string();
  EXPECT_EQ(result->weights_path, copy);
  ASSERT_TRUE(fs::exists(copy));
  EXPECT_EQ(influence::readInfluenceResults(copy).records.size(), array.records.size());
  const auto a = readJson(file_manifest), b = readJson(result->manifest_path);
  EXPECT_EQ(b.at("weights").at("path"), copy);
  EXPECT_EQ(a.at("samples"), b.at("samples"));
  EXPECT_EQ(a.at("final_loss"), b.at("final_loss"));
}

TEST_F(DistillNodeTest, CancelKeepsTheCheckpointAndWritesNoCoreset) {
  auto g = goal("cancelled");
  g.iterations = 1000000;
  client_.send(g);
  ASSERT_TRUE(client_.waitForFeedback(
      [](const auto& f) {
        return !f.empty() && f.back().progress.stage == "distill" && f.back().progress.done >= 6;
      },
      120.0));
  client_.client().cancelGoal();
  ASSERT_TRUE(client_.wait(60.0));
  EXPECT_EQ(client_.state(), State::PREEMPTED);
  EXPECT_FALSE(client_.result()->success);
  EXPECT_TRUE(fs::exists(fs::path(g.output_dir) / "distill.ckpt"));
  EXPECT_FALSE(fs::exists(fs::path(g.output_dir) / "coreset.bag"));
  EXPECT_FALSE(fs::exists(fs::path(g.output_dir) / "manifest.json"));
}

TEST_F(DistillNodeTest, BadGoalsAreAbortedWithTheReason) {
  struct Case {
    std::function<void(ftncfm_msgs::DistillGoal&)> edit;
    std::string reason;
  };
  const std::vector<Case> cases = {
      {[](auto& g) { g.data_ratio = 0.0; }, "ratio must lie in (0, 1]"},
      {[](auto& g) { g.data_ratio = -0.1; }, "ratio must lie in (0, 1]"},
      {[](auto& g) { g.data_ratio = 1.5; }, "ratio must lie in (0, 1]"},
      {[](auto& g) { g.weights_path = "/nonexistent/influence.json"; },
       "weights file '/nonexistent/influence.json' does not exist"},
      {[](auto& g) { g.method = "best"; }, "unknown method 'best'"},
      {[](auto& g) { g.output_dir.clear(); }, "output_dir is empty"},
      {[](auto& g) { g.use_weights_topic = true; }, "give one"},
  };
  for (const auto& c : cases) {
    auto g = goal("bad");
    c.edit(g);
    SCOPED_TRACE(c.reason);
    EXPECT_EQ(client_.run(g, 30.0), State::ABORTED);
    ASSERT_TRUE(client_.result());
    EXPECT_FALSE(client_.result()->success);
    EXPECT_NE(client_.result()->error.find(c.reason), std::string::npos) << client_.result()->error;
  }
  EXPECT_FALSE(fs::exists(dir_->file("bad")));  // nothing written for a refused goal
}

// Distill workers need independent tasks: a node configured with one and not the other refuses to
// start, naming both, before any goal.
TEST_F(DistillNodeTest, WorkersWithoutIndependentTasksAreRefusedAtStart) {
  ros::NodeHandle nh("~bad_workers");
  nh.setParam("distill_workers", true);
  nh.setParam("independent_tasks", false);
  try {
    DistillNodeParams::loadFromROS(nh);
    FAIL() << "distill_workers without independent_tasks was accepted";
  } catch (const std::invalid_argument& error) {
    const std::string why = error.what();
    EXPECT_NE(why.find("distill_workers"), std::string::npos) << why;
    EXPECT_NE(why.find("needs independent_tasks: true"), std::string::npos) << why;
  }
  nh.setParam("independent_tasks", true);
  EXPECT_TRUE(DistillNodeParams::loadFromROS(nh).distill_workers);
}

}  // namespace
}  // namespace ftncfm::distill

int main(int argc, char** argv) {
  return ftncfm::test::runNodeTests(argc, argv, "test_distill_node");
}
