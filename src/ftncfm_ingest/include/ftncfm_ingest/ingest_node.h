// The ingest node: reads ~parameters, runs the ingest off the callback thread, writes the cache,
// publishes a latched ftncfm_msgs/PipelineStatus on ~status and logs progress.
#pragma once

#include <ros/ros.h>

#include <string>

namespace ftncfm::ingest {

class IngestNode {
 public:
  explicit IngestNode(ros::NodeHandle& private_nh);
  // Runs until the ingest ends (or, with ~keep_alive, until shutdown); returns the exit code.
  int run();

 private:
  ros::NodeHandle nh_;
};

}  // namespace ftncfm::ingest
