// The latest message of a topic, kept for a job that may start before or after it arrives (the
// stage-1 records a stage-2 or stage-3 goal takes from a latched topic instead of a file). The
// subscriber callback only stores the pointer; the job thread waits for it, polling its cancel
// token.
#pragma once

#include <ros/ros.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <string>

#include "ftncfm_core/progress.h"

namespace ftncfm_ros {

template <class Message>
class LatestMessage {
 public:
  using ConstPtr = typename Message::ConstPtr;

  LatestMessage(ros::NodeHandle& nh, const std::string& topic)
      : sub_(nh.subscribe(topic, 1, &LatestMessage::onMessage, this)) {}
  LatestMessage(const LatestMessage&) = delete;
  LatestMessage& operator=(const LatestMessage&) = delete;

  std::string topic() const { return sub_.getTopic(); }

  ConstPtr latest() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return latest_;
  }

  // The latest message, waiting up to timeout_s for the first. Throws ftncfm::Cancelled when the
  // token is set and std::runtime_error naming the topic when nothing came in time.
  ConstPtr wait(double timeout_s, const ftncfm::CancelToken& cancel) const {
    std::unique_lock<std::mutex> lock(mutex_);
    const auto deadline =
        std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (!latest_ && !cancel.cancelled() && std::chrono::steady_clock::now() < deadline) {
      arrived_.wait_for(lock, std::chrono::milliseconds(100));  // woken by a message
    }
    if (cancel.cancelled()) throw ftncfm::Cancelled();
    if (!latest_) {
      throw std::runtime_error("no message arrived on " + sub_.getTopic() + " within " +
                               std::to_string(timeout_s) + " s");
    }
    return latest_;
  }

 private:
  void onMessage(const ConstPtr& message) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      latest_ = message;
    }
    arrived_.notify_all();
  }

  mutable std::mutex mutex_;
  mutable std::condition_variable arrived_;
  ConstPtr latest_;
  ros::Subscriber sub_;
};

}  // namespace ftncfm_ros
