// A latched ftncfm_msgs/PipelineStatus topic: the last state of a node is always visible to late
// subscribers (rviz, rostopic echo, the pipeline supervisor). Every state also goes to /diagnostics
// (status_diagnostics.h), as the task named by the status topic.
#pragma once

#include <ros/ros.h>

#include <mutex>
#include <string>

#include "ftncfm_core/progress.h"
#include "ftncfm_ros/status_diagnostics.h"

namespace ftncfm_ros {

class StatusPublisher {
 public:
  StatusPublisher(ros::NodeHandle& nh, const std::string& topic, const std::string& node_name);

  void idle(const std::string& message = "");
  void running(const ftncfm::Progress& progress, const std::string& message = "");
  void succeeded(const std::string& message);
  void failed(const std::string& error);
  void cancelled(const std::string& message = "cancelled");

 private:
  void publish(uint8_t state, const ftncfm::Progress& progress, const std::string& message);

  ros::Publisher pub_;
  std::string node_name_;
  ftncfm::Progress last_;
  std::mutex mutex_;
  StatusDiagnostics diagnostics_;
};

}  // namespace ftncfm_ros
