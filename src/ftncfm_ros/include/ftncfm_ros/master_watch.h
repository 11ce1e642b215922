// What a node running a long job sees of the ROS master it registered with (issue 15). roscpp
// keeps the connections it has when the master goes (topics and a client's action connection go
// on), but it never registers again with a master that was restarted: that master knows none of
// the node's services or topics, so a worker that looks a service up waits for ever. A
// coordinator checks this during its job and ends the job saying so instead of hanging.
#pragma once

#include <string>

namespace ftncfm_ros {

class MasterWatch {
 public:
  // `own_service`: a service this node advertised (its full name), the registration checked.
  // `unreachable_limit`: seconds the master may be unreachable before check() reports it.
  MasterWatch(std::string own_service, double unreachable_limit);

  // At most one look-up per `period` seconds (the master is asked over XML-RPC). Returns "" while
  // the master is there and knows own_service, else why not: "the ROS master at URI was restarted
  // (it no longer knows SERVICE, and roscpp does not register again): ..." or "the ROS master at
  // URI has been unreachable for N s: ...". `now`: a monotonic clock in seconds.
  std::string check(double now, double period = 1.0);

 private:
  std::string own_service_;
  double unreachable_limit_;
  double last_check_ = -1e300;
  double unreachable_since_ = -1.0;  // < 0: reachable at the last look-up
};

}  // namespace ftncfm_ros
