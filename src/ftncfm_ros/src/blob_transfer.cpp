#include "ftncfm_ros/blob_transfer.h"

#include <algorithm>
#include <stdexcept>

namespace ftncfm_ros {

BlobServer::BlobServer(ros::NodeHandle& nh, const std::string& service, uint32_t max_piece_bytes)
    : max_piece_bytes_(std::max<uint32_t>(max_piece_bytes, 1)),
      server_(nh.advertiseService(service, &BlobServer::fetch, this)) {}

void BlobServer::serve(const std::vector<ftncfm::BlobInfo>& blobs) {
  std::lock_guard<std::mutex> lock(mutex_);
  blobs_.clear();
  for (const ftncfm::BlobInfo& blob : blobs) blobs_[blob.checksum] = blob;
}

void BlobServer::clear() { serve({}); }

bool BlobServer::fetch(ftncfm_msgs::FetchBlob::Request& req,
                       ftncfm_msgs::FetchBlob::Response& res) {
  ftncfm::BlobInfo blob;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = blobs_.find(req.checksum);
    if (it == blobs_.end()) {
      res.found = false;
      res.error = "no blob " + req.checksum + " is served (only the current job's files are)";
      return true;
    }
    blob = it->second;
  }
  try {
    const uint32_t n = std::min(std::max<uint32_t>(req.max_bytes, 1), max_piece_bytes_);
    res.data = ftncfm::readFilePiece(blob.path, req.offset, n, &res.total_bytes);
    res.found = true;
  } catch (const std::exception& err) {
    res.found = false;
    res.error = err.what();
  }
  return true;
}

std::string fetchBlob(ros::NodeHandle& nh, const std::string& service,
                      const ftncfm::BlobCache& cache, const std::string& checksum, uint64_t bytes,
                      uint32_t piece_bytes) {
  ros::ServiceClient client = nh.serviceClient<ftncfm_msgs::FetchBlob>(service);
  return cache.ensure(checksum, bytes, [&](uint64_t offset, uint64_t* total) {
    ftncfm_msgs::FetchBlob srv;
    srv.request.checksum = checksum;
    srv.request.offset = offset;
    srv.request.max_bytes = piece_bytes;
    if (!client.call(srv)) {
      throw std::runtime_error("FetchBlob call to " + service + " failed for blob " + checksum);
    }
    if (!srv.response.found) throw std::runtime_error("FetchBlob: " + srv.response.error);
    *total = srv.response.total_bytes;
    return srv.response.data;
  });
}

}  // namespace ftncfm_ros
