// An actionlib server for one long job at a time, in the ros_controllers style: the job runs on the
// action server's own thread (never the callback thread), reports ftncfm::Progress as feedback and
// on a latched status topic, and a cancel request sets the job's CancelToken. The job returns a
// Result; every ftncfm action result has `success` and `error` fields, which this class fills on
// failure. A ROS master restarted under the node shuts it down between jobs (IdleMasterWatch): the
// node's main returns masterRestartExitStatus().
#pragma once

#include <actionlib/server/simple_action_server.h>
#include <ros/ros.h>

#include <atomic>
#include <functional>
#include <memory>
#include <string>

#include "ftncfm_core/progress.h"
#include "ftncfm_ros/conversions.h"
#include "ftncfm_ros/master_watch.h"
#include "ftncfm_ros/status_publisher.h"

namespace ftncfm_ros {

template <class ActionSpec>
class JobActionServer {
 public:
  ACTION_DEFINITION(ActionSpec);
  // The job gets the goal, a progress sink and a cancel token; it throws ftncfm::Cancelled when the
  // token is set and any std::exception on failure. It must leave nothing half-written either way.
  using Job =
      std::function<Result(const Goal&, const ftncfm::ProgressSink&, const ftncfm::CancelToken&)>;

  JobActionServer(ros::NodeHandle& nh, const std::string& action_name, Job job,
                  double feedback_rate_hz = 10.0)
      : job_(std::move(job)),
        status_(nh, action_name + "/status_summary", ros::this_node::getName()),
        min_feedback_period_(feedback_rate_hz > 0 ? 1.0 / feedback_rate_hz : 0.0),
        server_(
            nh, action_name, [this](const GoalConstPtr& goal) { execute(goal); }, false),
        master_watch_(nh, action_name, [this] { return busy_.load(); }) {
    server_.registerPreemptCallback([this] {
      if (token_) token_->cancel();
    });
    server_.start();
  }

  StatusPublisher& status() { return status_; }

 private:
  void execute(const GoalConstPtr& goal) {
    busy_ = true;
    token_ = std::make_shared<ftncfm::CancelToken>();
    last_feedback_ = ros::WallTime(0);
    last_stage_.clear();
    const auto sink = [this](const ftncfm::Progress& progress) { report(progress); };
    Result result;
    try {
      result = job_(*goal, sink, *token_);
      result.success = true;
      status_.succeeded("done");
      server_.setSucceeded(result);
    } catch (const ftncfm::Cancelled&) {
      result.success = false;
      result.error = "cancelled";
      status_.cancelled();
      server_.setPreempted(result, "cancelled");
    } catch (const std::exception& err) {
      ROS_ERROR_STREAM(ros::this_node::getName() << ": job failed: " << err.what());
      result.success = false;
      result.error = err.what();
      status_.failed(err.what());
      server_.setAborted(result, err.what());
    }
    token_.reset();
    busy_ = false;
  }

  void report(const ftncfm::Progress& progress) {
    const ros::WallTime now = ros::WallTime::now();
    const bool finished = progress.total > 0 && progress.done >= progress.total;
    if (progress.stage == last_stage_ && !finished &&
        (now - last_feedback_).toSec() < min_feedback_period_) {
      return;
    }
    last_feedback_ = now;
    last_stage_ = progress.stage;
    Feedback feedback;
    feedback.progress = toRos(progress);
    server_.publishFeedback(feedback);
    status_.running(progress);
  }

  Job job_;
  StatusPublisher status_;
  double min_feedback_period_;
  ros::WallTime last_feedback_;
  std::string last_stage_;
  std::shared_ptr<ftncfm::CancelToken> token_;
  std::atomic<bool> busy_{false};
  actionlib::SimpleActionServer<ActionSpec> server_;
  IdleMasterWatch master_watch_;  // last: gone before what it looks at
};

}  // namespace ftncfm_ros
