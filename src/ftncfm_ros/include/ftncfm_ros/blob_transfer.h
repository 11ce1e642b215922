// Files moved from a coordinator to its workers over ROS (ftncfm_msgs/FetchBlob), so workers on
// other machines need no shared file system: the coordinator serves the current job's files by
// checksum, a worker fetches them piece by piece into its BlobCache. Used by stage 1
// (influence_coordinator / influence_worker) and stage 3 (distill_node / distill_worker).
#pragma once

#include <ftncfm_msgs/FetchBlob.h>
#include <ros/ros.h>

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "ftncfm_core/blob_cache.h"

namespace ftncfm_ros {

class BlobServer {
 public:
  // Advertises `service` on nh; one answer carries at most max_piece_bytes.
  BlobServer(ros::NodeHandle& nh, const std::string& service, uint32_t max_piece_bytes);

  // Replaces the files served (only the current job's files are: a finished job's are not).
  void serve(const std::vector<ftncfm::BlobInfo>& blobs);
  void clear();

 private:
  bool fetch(ftncfm_msgs::FetchBlob::Request& req, ftncfm_msgs::FetchBlob::Response& res);

  uint32_t max_piece_bytes_;
  std::mutex mutex_;
  std::map<std::string, ftncfm::BlobInfo> blobs_;  // by checksum
  ros::ServiceServer server_;
};

// The blob `checksum` of `bytes` bytes in `cache`, fetched through `service` in pieces of
// piece_bytes when it is not cached yet; returns its path. Throws std::runtime_error naming the
// blob when the service fails or the coordinator does not serve it.
std::string fetchBlob(ros::NodeHandle& nh, const std::string& service,
                      const ftncfm::BlobCache& cache, const std::string& checksum, uint64_t bytes,
                      uint32_t piece_bytes);

}  // namespace ftncfm_ros
