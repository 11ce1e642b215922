#include "ftncfm_ros/master_watch.h"

#include <ros/master.h>
#include <ros/service.h>

#include <atomic>
#include <cstdio>
#include <limits>
#include <utility>

namespace ftncfm_ros {

MasterWatch::MasterWatch(std::string own_service, double unreachable_limit, std::string consequence)
    : own_service_(std::move(own_service)),
      unreachable_limit_(unreachable_limit),
      consequence_(std::move(consequence)) {}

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
         own_service_ + ", and roscpp does not register again): " + consequence_;
}

namespace {
std::atomic<int> g_exit_status{0};
}  // namespace

int masterRestartExitStatus() { return g_exit_status.load(); }

// roscpp advertises ~get_loggers for every node, so the same look-up fits every node. A master
// that is only away is waited for (infinite limit): the node is fine once the same one is back.
IdleMasterWatch::IdleMasterWatch(const ros::NodeHandle& nh, const std::string& action,
                                 std::function<bool()> busy, double period)
    : IdleMasterWatch(nh, std::move(busy), period,
                      "nothing can reach its action " + nh.resolveName(action) + " any more") {}

IdleMasterWatch::IdleMasterWatch(const ros::NodeHandle& nh, const WorkerOf& worker, double period)
    : IdleMasterWatch(
          nh, [] { return false; }, period,
          "no coordinator at " + worker.coordinator +
              " hears its heartbeats any more (the new master knows none of its "
              "topics), so none would count its work") {}

IdleMasterWatch::IdleMasterWatch(const ros::NodeHandle& nh, std::function<bool()> busy,
                                 double period, const std::string& lost)
    : watch_(ros::this_node::getName() + "/get_loggers", std::numeric_limits<double>::infinity(),
             lost + "; the node exits with status " + std::to_string(kExitMasterRestarted) +
                 " to be started again, registered with the new master (respawn=\"true\" does "
                 "that; a launch with required=\"true\", as the pipeline's, ends: launch it "
                 "again)"),
      busy_(std::move(busy)),
      spinner_(1, &queue_) {
  ros::NodeHandle own(nh);
  own.setCallbackQueue(&queue_);
  timer_ = own.createSteadyTimer(ros::WallDuration(period),
                                 [this](const ros::SteadyTimerEvent&) { look(); });
  spinner_.start();
}

IdleMasterWatch::~IdleMasterWatch() {
  timer_.stop();
  spinner_.stop();
}

void IdleMasterWatch::look() {
  const bool idle = !busy_();
  const bool idle_before = idle_before_;
  idle_before_ = idle;
  if (g_exit_status.load() != 0) return;  // already reported
  const std::string reason = watch_.check(ros::SteadyTime::now().toSec(), 0.0);
  if (reason.empty()) return;
  if (!idle || !idle_before) {
    if (!busy_reported_) {
      ROS_WARN_STREAM(ros::this_node::getName()
                      << ": " << reason << " (after the running goal ends)");
      busy_reported_ = true;
    }
    return;
  }
  ROS_ERROR_STREAM(ros::this_node::getName() << ": " << reason);
  g_exit_status = kExitMasterRestarted;
  ros::requestShutdown();
}

}  // namespace ftncfm_ros
