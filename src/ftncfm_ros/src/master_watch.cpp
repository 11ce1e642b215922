#include "ftncfm_ros/master_watch.h"

#include <ros/master.h>
#include <ros/service.h>

#include <cstdio>
#include <utility>

namespace ftncfm_ros {

MasterWatch::MasterWatch(std::string own_service, double unreachable_limit)
    : own_service_(std::move(own_service)), unreachable_limit_(unreachable_limit) {}

std::string MasterWatch::check(double now, double period) {
  if (now - last_check_ < period) return "";
  last_check_ = now;
  const std::string master = ros::master::getURI();
  if (!ros::master::check()) {
    if (unreachable_since_ < 0) unreachable_since_ = now;
    if (now - unreachable_since_ <= unreachable_limit_) return "";
    char seconds[32];
    std::snprintf(seconds, sizeof(seconds), "%.0f", now - unreachable_since_);
    return "the ROS master at " + master + " has been unreachable for " + seconds +
           " s: workers cannot look up this node's services; start the master again, then this "
           "node and its workers";
  }
  unreachable_since_ = -1.0;
  if (ros::service::exists(own_service_, false)) return "";
  return "the ROS master at " + master + " was restarted under this node (it no longer knows " +
         own_service_ +
         ", and roscpp does not register again): workers cannot reach this node; restart it and "
         "its workers, then send the goal again";
}

}  // namespace ftncfm_ros
