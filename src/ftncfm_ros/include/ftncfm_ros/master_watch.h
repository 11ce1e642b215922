// What a node running a long job sees of the ROS master it registered with (issue 15). roscpp
// keeps the connections it has when the master goes (topics and a client's action connection go
// on), but it never registers again with a master that was restarted: that master knows none of
// the node's services or topics, so a worker that looks a service up waits for ever. A
// coordinator checks this during its job and ends the job saying so instead of hanging; every
// JobActionServer node checks it between jobs and exits (IdleMasterWatch).
#pragma once

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <functional>
#include <string>

namespace ftncfm_ros {

class MasterWatch {
 public:
  // `own_service`: a service this node advertised (its full name), the registration checked.
  // `unreachable_limit`: seconds the master may be unreachable before check() reports it.
  // `consequence`: what the restart means for this node and what to do, after the colon.
  MasterWatch(std::string own_service, double unreachable_limit,
              std::string consequence =
                  "workers cannot reach this node; restart it and its "
                  "workers, then send the goal again");

  // At most one look-up per `period` seconds (the master is asked over XML-RPC). Returns "" while
  // the master is there and knows own_service, else why not: "the ROS master at URI was restarted
  // (it no longer knows SERVICE, and roscpp does not register again): ..." or "the ROS master at
  // URI has been unreachable for N s: ...". `now`: a monotonic clock in seconds.
  std::string check(double now, double period = 1.0);

 private:
  std::string own_service_;
  double unreachable_limit_;
  std::string consequence_;
  double last_check_ = -1e300;
  double unreachable_since_ = -1.0;  // < 0: reachable at the last look-up
};

// The exit status of a node that shut itself down because the master was restarted under it:
// EX_TEMPFAIL, started again it works (roslaunch's respawn="true" does that).
constexpr int kExitMasterRestarted = 75;

// 0, or kExitMasterRestarted once an IdleMasterWatch shut this node down: what main returns.
int masterRestartExitStatus();

// An idle node whose master was restarted is out of reach for good (nothing new can find its
// action), and its process lives, so respawn never notices. This watch looks once a `period`
// (on its own thread: a slow master never holds up the node's callbacks) and, while `busy()` is
// false for two looks in a row (a job's result gets out first; the job itself is left to finish:
// its client's connection outlives the master), logs an error naming the master and `action`
// and shuts the node down with kExitMasterRestarted.
class IdleMasterWatch {
 public:
  IdleMasterWatch(const ros::NodeHandle& nh, const std::string& action, std::function<bool()> busy,
                  double period = 1.0);
  // A worker of `coordinator` (not an action server): the new master knows none of its topics, so
  // no coordinator hears its heartbeats again (a relaunched one would call it dead and give its
  // shards to others). Never busy: a shard in hand cannot be delivered to anyone who counts it.
  struct WorkerOf {
    std::string coordinator;
  };
  IdleMasterWatch(const ros::NodeHandle& nh, const WorkerOf& worker, double period = 1.0);
  ~IdleMasterWatch();
  IdleMasterWatch(const IdleMasterWatch&) = delete;
  IdleMasterWatch& operator=(const IdleMasterWatch&) = delete;

 private:
  // `lost`: what the restart cost the node, before the exit's explanation.
  IdleMasterWatch(const ros::NodeHandle& nh, std::function<bool()> busy, double period,
                  const std::string& lost);
  void look();

  MasterWatch watch_;
  std::function<bool()> busy_;
  bool idle_before_ = true;
  bool busy_reported_ = false;
  ros::CallbackQueue queue_;
  ros::AsyncSpinner spinner_;
  ros::SteadyTimer timer_;
};

}  // namespace ftncfm_ros
