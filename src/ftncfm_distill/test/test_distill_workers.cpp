// distill_node with distill workers (distill_workers.test, distill_worker_faults.test): the
// coreset assembled from the workers' tasks equals the one a single process makes with the
// node's own parameters, bit for bit, whether two workers shared the tasks or one of them crashed
// in the middle of its task and the other took it over.
#include <ftncfm_msgs/DistillAction.h>
#include <ftncfm_msgs/WorkerHeartbeat.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>

#include "ftncfm_core/checksum.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_distill/distill_node.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "ftncfm_ros/test_support/action_test_client.h"

namespace ftncfm::distill {
namespace {

namespace fs = std::filesystem;
using State = actionlib::SimpleClientGoalState;
using Client = ftncfm::test::ActionTestClient<ftncfm_msgs::DistillAction>;

nlohmann::json manifestSamples(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in).at("samples");
}

class DistillWorkersTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ftncfm::test::TempDir("distill_workers");
    files_ = ftncfm::test::writeModelFixture(dir_->str());
  }
  static void TearDownTestSuite() { delete dir_; }

  void SetUp() override {
    // Task checkpoints of earlier runs would let a worker finish without working.
    const std::string root = ros::NodeHandle("~").param<std::string>("work_root", "");
    std::error_code ignored;
    if (!root.empty() && fs::exists(root)) {
      for (const auto& entry : fs::recursive_directory_iterator(root, ignored)) {
        if (entry.path().extension() == ".ckpt") fs::remove(entry.path(), ignored);
      }
    }
    heartbeats_ = nh_.subscribe<ftncfm_msgs::WorkerHeartbeat>(
        "/distill_node/heartbeats", 100, [this](const ftncfm_msgs::WorkerHeartbeat::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex_);
          seen_workers_.insert(m->worker_id);
          if (m->state == ftncfm_msgs::WorkerHeartbeat::DISTILLING) {
            distilling_[m->shard_id].insert(m->worker_id);
          }
        });
    ASSERT_TRUE(client_.connect(30.0)) << "no distill_node action server";
    // Both workers are up and polling before the goal goes out.
    ASSERT_TRUE(ftncfm::test::waitUntil(
        [this] {
          std::lock_guard<std::mutex> lock(mutex_);
          return seen_workers_.size() >= 2;
        },
        30.0))
        << "the two distill workers never sent a heartbeat";
  }

  ftncfm_msgs::DistillGoal goal(const std::string& out_name) const {
    ftncfm_msgs::DistillGoal g;
    g.dataset_path = files_.dataset_path;
    g.guide_path = files_.model_path;
    g.method = "uniform_ncfm";
    g.data_ratio = 0.2;
    g.iterations = 12;
    g.seed = 5;
    g.output_dir = dir_->file(out_name);
    return g;
  }

  // The same goal run in this process with the node's own parameters (read back from the
  // parameter server), tasks one after another.
  CoresetJobResult oneProcess(const ftncfm_msgs::DistillGoal& g) const {
    const DistillNodeParams node = DistillNodeParams::loadFromROS(ros::NodeHandle("/distill_node"));
    ftncfm_msgs::DistillGoal local = g;
    local.output_dir = g.output_dir + "_one_process";
    return runCoresetJob(distillJobSpec(local, node.defaults));
  }

  void expectOneProcessCoreset(const ftncfm_msgs::DistillGoal& g) {
    ASSERT_EQ(client_.run(g, 180.0), State::SUCCEEDED) << client_.result()->error;
    const auto result = client_.result();
    EXPECT_EQ(result->budgets, (std::vector<uint32_t>{4, 3}));
    EXPECT_EQ(result->iterations, 24u);  // 12 per task
    const CoresetJobResult reference = oneProcess(g);
    EXPECT_EQ(fileChecksum(result->output_bag), fileChecksum(reference.bag_path));
    EXPECT_EQ(manifestSamples(result->manifest_path), manifestSamples(reference.manifest_path));
    EXPECT_EQ(result->final_loss, reference.final_loss);
    // Feedback of the distill stage never goes back and ends at every task's iterations.
    uint64_t last = 0;
    for (const auto& f : client_.feedback()) {
      if (f.progress.stage != "distill" || f.progress.total == 0) continue;
      EXPECT_GE(f.progress.done, last);
      EXPECT_EQ(f.progress.total, 24u);
      last = f.progress.done;
    }
    EXPECT_EQ(last, 24u);
  }

  static ftncfm::test::TempDir* dir_;
  static ftncfm::test::ModelFixtureFiles files_;
  ros::NodeHandle nh_;
  Client client_{"/distill_node/distill"};
  ros::Subscriber heartbeats_;
  std::mutex mutex_;
  std::set<std::string> seen_workers_;
  std::map<uint32_t, std::set<std::string>> distilling_;  // task -> workers seen distilling it
};

ftncfm::test::TempDir* DistillWorkersTest::dir_ = nullptr;
ftncfm::test::ModelFixtureFiles DistillWorkersTest::files_;

TEST_F(DistillWorkersTest, TwoWorkersShareTheTasksAndGiveTheOneProcessCoreset) {
  expectOneProcessCoreset(goal("two_workers"));
  std::lock_guard<std::mutex> lock(mutex_);
  ASSERT_EQ(distilling_.size(), 2u) << "a task was never seen being distilled";
  std::set<std::string> workers;
  for (const auto& [task, by] : distilling_) workers.insert(by.begin(), by.end());
  EXPECT_EQ(workers, (std::set<std::string>{"distill_worker_a", "distill_worker_b"}));
}

TEST_F(DistillWorkersTest, AKilledWorkersTaskIsReassignedAndTheCoresetIsUnchanged) {
  expectOneProcessCoreset(goal("worker_killed"));
  std::lock_guard<std::mutex> lock(mutex_);
  // The crashed worker's task was finished by the other one.
  bool taken_over = false;
  for (const auto& [task, by] : distilling_) {
    taken_over = taken_over || (by.count("distill_worker_dies") && by.count("distill_worker_slow"));
  }
  EXPECT_TRUE(taken_over) << "no task went from distill_worker_dies to distill_worker_slow";
}

}  // namespace
}  // namespace ftncfm::distill

int main(int argc, char** argv) {
  return ftncfm::test::runNodeTests(argc, argv, "test_distill_workers");
}
