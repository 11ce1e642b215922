// What every worker of a coordinator shares (stage 1's influence_worker, stage 3's
// distill_worker): its parameters, its heartbeats on <coordinator>/heartbeats (idle or busy, from a
// timer, so a long piece of work keeps its shard alive) and its blob cache fed by the
// coordinator's <coordinator>/fetch_blob, and its diagnostics (the heartbeat's state and progress,
// the last failed assignment). The protocol: docs/influence.md, "Workers".
#pragma once

#include <ftncfm_msgs/WorkerHeartbeat.h>
#include <ros/ros.h>

#include <cstdint>
#include <mutex>
#include <string>

#include "ftncfm_core/blob_cache.h"
#include "ftncfm_ros/master_watch.h"
#include "ftncfm_ros/status_diagnostics.h"

namespace ftncfm_ros {

struct ShardWorkerParams {
  std::string worker_id;        // default: the node's name
  std::string coordinator;      // namespace of the coordinator's services and heartbeat topic
  std::string work_dir;         // default: $ROS_HOME/<package>/<worker_id> (~/.ros/... without it)
  int threads = 1;              // torch threads while working
  double heartbeat_rate = 5.0;  // Hz
  double poll_period = 0.5;     // s between asks when the coordinator is away
  uint32_t blob_piece_bytes = 4u << 20;  // bytes per FetchBlob call

  // Reads the private parameters of nh (coordinator defaults to default_coordinator, work_dir to
  // the package's folder under ROS_HOME); throws std::invalid_argument naming a bad value.
  static ShardWorkerParams loadFromROS(const ros::NodeHandle& nh,
                                       const std::string& default_coordinator,
                                       const std::string& package);
};

class ShardWorker {
 public:
  ShardWorker(ros::NodeHandle& nh, const ShardWorkerParams& params);

  const ShardWorkerParams& params() const { return params_; }
  ros::NodeHandle& nodeHandle() { return nh_; }
  std::string service(const std::string& name) const { return params_.coordinator + "/" + name; }

  // The heartbeat's content from now on.
  void busy(uint8_t state, const std::string& job_id, uint32_t shard_id, uint32_t total);
  void progress(uint32_t done);
  void idle();
  // A failed assignment: logged, and the last error of the diagnostics.
  void failed(const std::string& error);

  // The blob's path in the cache, fetched from the coordinator when missing.
  std::string fetch(const std::string& checksum, uint64_t bytes);

  // Sleeps `seconds` (between asks).
  static void pause(double seconds);

  // Until ROS shuts down (also by the master watch): asks <coordinator>/<request> for work
  // (Service: a request with worker_id, a response with assigned and retry_after), hands each
  // assignment to work() and goes idle after it. A failed assignment is logged as
  // "<describe(response)> failed: why".
  template <typename Service, typename Work, typename Describe>
  void serve(const std::string& request, Work work, Describe describe) {
    ros::ServiceClient client = nh_.serviceClient<Service>(service(request));
    while (ros::ok()) {
      if (!client.waitForExistence(ros::Duration(params_.poll_period))) continue;
      Service srv;
      srv.request.worker_id = params_.worker_id;
      if (!client.call(srv)) {
        pause(params_.poll_period);
        continue;
      }
      if (!srv.response.assigned) {
        pause(srv.response.retry_after > 0 ? srv.response.retry_after : params_.poll_period);
        continue;
      }
      try {
        work(srv.response);
      } catch (const std::exception& err) {
        failed(describe(srv.response) + " failed: " + err.what());
        pause(params_.poll_period);
      }
      idle();
    }
  }

 private:
  void heartbeat(const ros::TimerEvent&);

  ShardWorkerParams params_;
  ros::NodeHandle nh_;
  ftncfm::BlobCache cache_;
  StatusDiagnostics diagnostics_;  // before the timer that updates it
  ros::Publisher heartbeat_pub_;
  ros::Timer heartbeat_timer_;
  std::mutex mutex_;  // guards the heartbeat fields
  ftncfm_msgs::WorkerHeartbeat beat_;
  // A master restarted under the worker: it exits (kExitMasterRestarted) instead of working on
  // unheard; serve() returns once ROS shuts down, and main returns masterRestartExitStatus().
  IdleMasterWatch master_watch_;
};

}  // namespace ftncfm_ros
