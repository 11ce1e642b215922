// One stage goal through actionlib: wait for the stage node's server, send, forward feedback,
// and fail clearly when the goal does not succeed or the server goes away mid-goal (a killed
// node: the goal would otherwise wait forever). Internal to pipeline_runner.cpp.
#pragma once

#include <actionlib/client/simple_action_client.h>
#include <ftncfm_msgs/Progress.h>
#include <ros/ros.h>

#include <functional>
#include <stdexcept>
#include <string>

#include "ftncfm_core/progress.h"

namespace ftncfm::bringup {

template <class Action>
typename Action::_action_result_type::_result_type callStageAction(
    const std::string& stage, const std::string& action_name,
    const typename Action::_action_goal_type::_goal_type& goal, double server_timeout_s,
    const std::function<void(const ftncfm_msgs::Progress&)>& on_progress) {
  using Client = actionlib::SimpleActionClient<Action>;
  using Feedback = typename Action::_action_feedback_type::_feedback_type;
  Client client(action_name, true);  // its own spinner thread: feedback arrives while we wait
  if (!client.waitForServer(ros::Duration(server_timeout_s))) {
    throw std::runtime_error("stage " + stage + ": no action server " + action_name + " after " +
                             std::to_string(server_timeout_s) + " s (is its node running?)");
  }
  client.sendGoal(goal, typename Client::SimpleDoneCallback(),
                  typename Client::SimpleActiveCallback(),
                  [&](const boost::shared_ptr<const Feedback>& feedback) {
                    on_progress(feedback->progress);
                  });
  while (!client.waitForResult(ros::Duration(0.5))) {
    if (!ros::ok()) {
      client.cancelGoal();
      throw Cancelled();
    }
    if (!client.isServerConnected()) {
      throw std::runtime_error("stage " + stage + ": action server " + action_name +
                               " went away mid-goal (its node died?); rerun to resume");
    }
  }
  const actionlib::SimpleClientGoalState state = client.getState();
  const auto result = client.getResult();
  if (state != actionlib::SimpleClientGoalState::SUCCEEDED || !result || !result->success) {
    throw std::runtime_error("stage " + stage + ": " + action_name + " ended " + state.toString() +
                             (result && !result->error.empty() ? ": " + result->error : ""));
  }
  return *result;
}

}  // namespace ftncfm::bringup
