#include "ftncfm_ros/status_publisher.h"

#include <ftncfm_msgs/PipelineStatus.h>

#include "ftncfm_ros/conversions.h"

namespace ftncfm_ros {

StatusPublisher::StatusPublisher(ros::NodeHandle& nh, const std::string& topic,
                                 const std::string& node_name)
    : pub_(nh.advertise<ftncfm_msgs::PipelineStatus>(topic, 1, /*latch=*/true)),
      node_name_(node_name),
      diagnostics_(pub_.getTopic()) {
  idle();
}

void StatusPublisher::idle(const std::string& message) {
  publish(ftncfm_msgs::PipelineStatus::IDLE, ftncfm::Progress{}, message);
}

void StatusPublisher::running(const ftncfm::Progress& progress, const std::string& message) {
  publish(ftncfm_msgs::PipelineStatus::RUNNING, progress, message);
}

void StatusPublisher::succeeded(const std::string& message) {
  ftncfm::Progress done = last_;
  done.done = done.total;
  done.eta_seconds = 0.0;
  publish(ftncfm_msgs::PipelineStatus::SUCCEEDED, done, message);
}

void StatusPublisher::failed(const std::string& error) {
  publish(ftncfm_msgs::PipelineStatus::FAILED, last_, error);
}

void StatusPublisher::cancelled(const std::string& message) {
  publish(ftncfm_msgs::PipelineStatus::CANCELLED, last_, message);
}

void StatusPublisher::publish(uint8_t state, const ftncfm::Progress& progress,
                              const std::string& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  last_ = progress;
  ftncfm_msgs::PipelineStatus msg;
  msg.header.stamp = ros::Time::now();
  msg.node = node_name_;
  msg.state = state;
  msg.progress = toRos(progress);
  msg.fraction_done = progress.total > 0 ? static_cast<float>(progress.done) / progress.total : 0.f;
  msg.message = message;
  pub_.publish(msg);
  diagnostics_.update(state, progress, message);
}

}  // namespace ftncfm_ros
