// Live mode of ingest_node (docs/ingest.md, "Live replay"): subscribes to every topic the ingest
// parameters name, writes what arrives into one bag (receive time = ros::Time::now(), so sim time
// under `rosbag play --clock`) and hands that bag to the file ingest: live and file mode share
// every parameter and every line of the ingest itself.
#pragma once

#include <ros/ros.h>
#include <rosbag/bag.h>
#include <topic_tools/shape_shifter.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>
#include <vector>

#include "ftncfm_core/progress.h"
#include "ftncfm_ingest/ingest_params.h"

namespace ftncfm_ros {
class StatusPublisher;
}

namespace ftncfm::ingest {

// ~mode: "files" (read ~bag_paths) or "live" (record first); throws std::invalid_argument otherwise.
bool liveMode(const ros::NodeHandle& private_nh);

// Live mode's recording phase, on the calling (worker) thread while another thread spins: records
// into ~live_bag until ~idle_timeout_s wall seconds pass without a message (after the first one;
// 0 = never) or ~finish_recording (std_srvs/Trigger) is called, reporting stage "record" on
// `status`. Returns the recorded bag for the file ingest. Throws std::invalid_argument on bad
// parameters (before recording), std::runtime_error when nothing arrived, ftncfm::Cancelled when
// `cancel` is set.
std::string recordLiveBag(ros::NodeHandle& private_nh, const IngestParams& params,
                          ftncfm_ros::StatusPublisher& status, const CancelToken& cancel);

// The topics a recording needs for `params`: every non-empty topic name, each once, in the order
// of IngestParams.
std::vector<std::string> recordedTopics(const IngestParams& params);

class LiveRecorder {
 public:
  // Opens `bag_path` for writing (its basename becomes the sample ids' bag, as in file mode) and
  // subscribes; throws std::runtime_error naming the path when the bag cannot be created.
  LiveRecorder(const IngestParams& params, const std::string& bag_path, uint32_t queue_size);

  uint64_t messages() const { return messages_; }
  // Wall seconds since the last message (a stopped /clock must not stop the idle timeout);
  // negative before the first one.
  double idleSeconds() const;
  // Unsubscribes and closes the bag; idempotent.
  void close();

 private:
  void record(const ros::MessageEvent<const topic_tools::ShapeShifter>& event,
              const std::string& topic);

  std::mutex mutex_;  // callbacks write on the spinning thread, close() runs on the worker
  rosbag::Bag bag_;
  std::vector<ros::Subscriber> subscribers_;
  std::atomic<uint64_t> messages_{0};
  std::atomic<int64_t> last_message_ns_{-1};  // steady clock
  bool warned_zero_time_ = false;
};

}  // namespace ftncfm::ingest
