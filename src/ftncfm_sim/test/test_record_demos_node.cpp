// Exercises record_demos_node over its service, its action and its topics.
#include <ftncfm_msgs/ListTasks.h>
#include <ftncfm_msgs/PipelineStatus.h>
#include <ftncfm_msgs/RecordDemosAction.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>

#include <unistd.h>
#include <atomic>
#include <filesystem>
#include <mutex>

#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_ros/test_support/action_test_client.h"

namespace {

namespace fs = std::filesystem;
using Client = ftncfm::test::ActionTestClient<ftncfm_msgs::RecordDemosAction>;

class RecordDemosNodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(client_.connect(30.0));
    status_sub_ = nh_.subscribe<ftncfm_msgs::PipelineStatus>(
        "/record_demos/record_demos/status_summary", 10,
        [this](const ftncfm_msgs::PipelineStatus::ConstPtr& msg) {
          std::lock_guard<std::mutex> lock(status_mutex_);
          last_status_ = *msg;
        });
    frame_sub_ = nh_.subscribe<sensor_msgs::Image>("/record_demos/camera/image_raw", 10,
                                                   [this](const sensor_msgs::Image::ConstPtr& msg) {
                                                     frame_width_ = msg->width;
                                                     ++frames_;
                                                   });
  }

  bool waitForStatus(uint8_t state, double seconds) {
    const ros::Time until = ros::Time::now() + ros::Duration(seconds);
    while (ros::Time::now() < until) {
      if (lastStatus().state == state) return true;
      ros::Duration(0.05).sleep();
    }
    return false;
  }

  ros::NodeHandle nh_;
  Client client_{"/record_demos/record_demos"};
  ros::Subscriber status_sub_, frame_sub_;
  // The status arrives on the spinner's thread: read it through lastStatus().
  ftncfm_msgs::PipelineStatus lastStatus() {
    std::lock_guard<std::mutex> lock(status_mutex_);
    return last_status_;
  }

  std::mutex status_mutex_;
  ftncfm_msgs::PipelineStatus last_status_;
  std::atomic<int> frames_{0};
  std::atomic<uint32_t> frame_width_{0};
  ftncfm::test::TempDir tmp_{"record_demos_node", ftncfm::test::TempDir::kPerTest};
  fs::path dir_ = tmp_.path();
};

TEST_F(RecordDemosNodeTest, ListTasksNamesEveryTaskWithFamilyAndInstruction) {
  ros::ServiceClient list = nh_.serviceClient<ftncfm_msgs::ListTasks>("/record_demos/list_tasks");
  ASSERT_TRUE(list.waitForExistence(ros::Duration(10.0)));
  ftncfm_msgs::ListTasks srv;
  ASSERT_TRUE(list.call(srv));
  EXPECT_GE(srv.response.names.size(), 8u);
  EXPECT_EQ(srv.response.families.size(), srv.response.names.size());
  EXPECT_EQ(srv.response.instructions.size(), srv.response.names.size());
  for (const auto& instruction : srv.response.instructions) EXPECT_FALSE(instruction.empty());
}

TEST_F(RecordDemosNodeTest, RecordsBagsWithFeedbackFramesAndFinalStatus) {
  ros::ServiceClient list = nh_.serviceClient<ftncfm_msgs::ListTasks>("/record_demos/list_tasks");
  ftncfm_msgs::ListTasks srv;
  ASSERT_TRUE(list.call(srv));
  // Frames flow for the whole recording: once the publisher is known, losing the first few to
  // the connection handshake does not matter.
  ASSERT_TRUE(ftncfm::test::waitUntil([this] { return frame_sub_.getNumPublishers() > 0; }, 10.0));

  ftncfm_msgs::RecordDemosGoal goal;
  goal.tasks = {srv.response.names.front()};
  goal.episodes_per_task = 2;
  goal.seed = 5;
  goal.output_dir = dir_.string();
  goal.compression = "lz4";
  ASSERT_EQ(client_.run(goal, 90.0), actionlib::SimpleClientGoalState::SUCCEEDED)
      << client_.result()->error;
  const auto result = client_.result();
  EXPECT_TRUE(result->success);
  EXPECT_EQ(result->episodes_recorded, 2u);
  ASSERT_EQ(result->bags.size(), 2u);
  for (const auto& bag : result->bags) EXPECT_TRUE(fs::exists(bag)) << bag;
  // Feedback arrives on its own topic, so it may trail the result.
  EXPECT_TRUE(client_.waitForFeedback(
      [](const auto& f) { return !f.empty() && f.back().progress.done >= 2u; }, 10.0));
  const auto all_feedback = client_.feedback();
  ASSERT_FALSE(all_feedback.empty());
  const ftncfm_msgs::Progress final_feedback = all_feedback.back().progress;
  EXPECT_EQ(final_feedback.stage, "record");
  EXPECT_EQ(final_feedback.total, 2u);
  EXPECT_EQ(final_feedback.done, 2u);
  EXPECT_TRUE(waitForStatus(ftncfm_msgs::PipelineStatus::SUCCEEDED, 5.0));
  EXPECT_FLOAT_EQ(lastStatus().fraction_done, 1.0f);
  EXPECT_GT(frames_.load(), 0);
  EXPECT_EQ(frame_width_.load(), 48u);
}

TEST_F(RecordDemosNodeTest, CancelStopsTheJobAndLeavesNoPartialBag) {
  ftncfm_msgs::RecordDemosGoal goal;
  goal.episodes_per_task = 50;  // far more than the test waits for
  goal.seed = 100;
  goal.output_dir = dir_.string();
  client_.send(goal);
  ASSERT_TRUE(client_.waitForFeedback(1, 60.0));
  client_.client().cancelGoal();
  ASSERT_TRUE(client_.wait(30.0));
  EXPECT_EQ(client_.state(), actionlib::SimpleClientGoalState::PREEMPTED);
  EXPECT_FALSE(client_.result()->success);
  EXPECT_EQ(client_.result()->error, "cancelled");
  EXPECT_TRUE(waitForStatus(ftncfm_msgs::PipelineStatus::CANCELLED, 5.0));
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().extension(), ".bag") << entry.path();
  }
}

TEST_F(RecordDemosNodeTest, BadGoalIsAbortedWithAClearError) {
  ftncfm_msgs::RecordDemosGoal goal;
  goal.tasks = {"no_such_task"};
  goal.episodes_per_task = 1;
  goal.output_dir = dir_.string();
  EXPECT_EQ(client_.run(goal, 10.0), actionlib::SimpleClientGoalState::ABORTED);
  EXPECT_NE(client_.result()->error.find("no_such_task"), std::string::npos)
      << client_.result()->error;
  EXPECT_TRUE(waitForStatus(ftncfm_msgs::PipelineStatus::FAILED, 5.0));
  EXPECT_NE(lastStatus().message.find("no_such_task"), std::string::npos);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "test_record_demos_node");
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  ros::shutdown();
  return result;
}
