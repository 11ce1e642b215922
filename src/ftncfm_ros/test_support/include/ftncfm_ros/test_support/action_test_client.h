// What every node test shares: a gtest main that spins ROS beside the tests, and an action client
// that connects, runs a goal to its end within a timeout and keeps every feedback message under a
// lock (callbacks arrive on the spinner's thread). Header-only, test use only (not installed).
#pragma once

#include <actionlib/client/simple_action_client.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <functional>
#include <mutex>
#include <string>
#include <vector>

namespace ftncfm::test {

inline int runNodeTests(int argc, char** argv, const std::string& name) {
  ros::init(argc, argv, name);
  ::testing::InitGoogleTest(&argc, argv);
  ros::AsyncSpinner spinner(1);
  spinner.start();
  return RUN_ALL_TESTS();
}

// Polls `condition` until it holds or `timeout_s` passes (wall time); returns its last value.
// Node tests wait on conditions with this, never on fixed sleeps.
inline bool waitUntil(const std::function<bool()>& condition, double timeout_s) {
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
  while (!condition()) {
    if (ros::WallTime::now() >= deadline) return condition();
    ros::WallDuration(0.01).sleep();
  }
  return true;
}

template <typename Action>
class ActionTestClient {
 public:
  using Client = actionlib::SimpleActionClient<Action>;
  using Goal = typename Action::_action_goal_type::_goal_type;
  using Feedback = typename Action::_action_feedback_type::_feedback_type;
  using Result = typename Action::_action_result_type::_result_type;

  explicit ActionTestClient(const std::string& action_name) : client_(action_name, true) {}

  bool connect(double timeout_s) { return client_.waitForServer(ros::Duration(timeout_s)); }

  // Sends the goal; feedback is recorded until the goal ends.
  void send(const Goal& goal) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      feedback_.clear();
    }
    client_.sendGoal(goal, typename Client::SimpleDoneCallback(),
                     typename Client::SimpleActiveCallback(),
                     [this](const typename Feedback::ConstPtr& f) {
                       std::lock_guard<std::mutex> lock(mutex_);
                       feedback_.push_back(*f);
                     });
  }
  // True when the goal ended within the timeout.
  bool wait(double timeout_s) { return client_.waitForResult(ros::Duration(timeout_s)); }
  // send + wait; returns the final state (LOST when the timeout passed first).
  actionlib::SimpleClientGoalState run(const Goal& goal, double timeout_s) {
    send(goal);
    if (!wait(timeout_s)) return actionlib::SimpleClientGoalState::LOST;
    return client_.getState();
  }
  // Waits until the feedback so far satisfies `condition` (polled; feedback may trail the
  // result, so this keeps waiting after the goal ended); true if it did within the timeout.
  bool waitForFeedback(const std::function<bool(const std::vector<Feedback>&)>& condition,
                       double timeout_s) {
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(timeout_s);
    for (;;) {
      if (condition(feedback())) return true;
      if (ros::WallTime::now() >= deadline) return false;
      ros::WallDuration(0.01).sleep();
    }
  }
  // Until a feedback of `stage` reports done >= at_least (for actions whose feedback is a
  // `progress`): the goal is then known to be mid-run, for the tests that kill or cancel it there.
  bool waitForProgress(const std::string& stage, uint64_t at_least, double timeout_s) {
    return waitForFeedback(
        [&](const std::vector<Feedback>& feedback) {
          for (const auto& f : feedback) {
            if (f.progress.stage == stage && f.progress.done >= at_least) return true;
          }
          return false;
        },
        timeout_s);
  }
  bool waitForFeedback(size_t n, double timeout_s) {
    return waitForFeedback([n](const std::vector<Feedback>& f) { return f.size() >= n; },
                           timeout_s);
  }

  std::vector<Feedback> feedback() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return feedback_;
  }
  size_t feedbackCount() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return feedback_.size();
  }
  typename Result::ConstPtr result() const { return client_.getResult(); }
  actionlib::SimpleClientGoalState state() const { return client_.getState(); }
  Client& client() { return client_; }

 private:
  // The feedback log is declared before the client, so the client (whose callbacks write to it
  // from the spinner thread) is destroyed first.
  mutable std::mutex mutex_;
  std::vector<Feedback> feedback_;
  Client client_;
};

}  // namespace ftncfm::test
