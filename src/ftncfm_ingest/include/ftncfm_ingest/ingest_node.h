// The ingest node: reads ~parameters, runs the ingest off the callback thread, writes the cache,
// publishes a latched ftncfm_msgs/PipelineStatus and logs progress. Two modes:
// - run once (default): ingests ~bag_paths into ~cache_path at start, status on ~status, then
//   exits (or stays up with ~keep_alive);
// - ~serve_action: true: the IngestBags action ~ingest_bags, one goal at a time, until shutdown
//   (status on ~ingest_bags/status_summary); the goal names the bags and the cache.
#pragma once

#include <ros/ros.h>

#include <functional>
#include <string>

#include "ftncfm_core/progress.h"
#include "ftncfm_ingest/ingest.h"

namespace ftncfm::ingest {

struct CacheWritten {
  std::string dataset_id;
  IngestReport report;
  size_t train_samples = 0, validation_samples = 0;
  std::string summary;
};

// Ingests params.bag_paths (files and folders) into cache_path, reporting stage "ingest" with a
// text per update (bags, episodes, samples, MB) and a log line every 2 s; warns about skipped
// episodes. Throws what ingestBags throws; the cache is written only on success.
CacheWritten ingestToCache(IngestParams params, const std::string& cache_path,
                           const std::function<void(const Progress&, const std::string&)>& report,
                           const CancelToken& cancel);

class IngestNode {
 public:
  explicit IngestNode(ros::NodeHandle& private_nh);
  // Runs until the ingest ends (or, with ~keep_alive or ~serve_action, until shutdown); returns
  // the exit code.
  int run();

 private:
  int runOnce();
  int serveAction();
  ros::NodeHandle nh_;
};

}  // namespace ftncfm::ingest
