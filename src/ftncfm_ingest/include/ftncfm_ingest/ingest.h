// Bag ingest: ROS 1 bags -> an ftncfm::Dataset, streamed episode by episode (docs/ingest.md).
// The interface is ROS-free; rosbag is used inside.
#pragma once

#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include "ftncfm_core/dataset.h"
#include "ftncfm_core/progress.h"
#include "ftncfm_ingest/ingest_params.h"

namespace ftncfm::ingest {

// Bad input, located: which bag, topic and (bag) time, when known.
class IngestError : public std::runtime_error {
 public:
  IngestError(const std::string& bag, const std::string& topic, double time_s,
              const std::string& problem);
  const std::string& bag() const { return bag_; }
  const std::string& topic() const { return topic_; }
  double time() const { return time_s_; }  // seconds; negative = not tied to a time
  const std::string& problem() const { return problem_; }

 private:
  std::string bag_, topic_, problem_;
  double time_s_;
};

struct IngestProgress {
  size_t bags_done = 0, bags_total = 0;
  size_t episodes_done = 0;  // kept or skipped
  size_t samples = 0;
  uint64_t bytes_done = 0, bytes_total = 0;        // bag file bytes (the current bag pro rata)
  uint64_t messages_done = 0, messages_total = 0;  // messages of the ingested topics
  std::string current_bag;
};
using IngestProgressCallback = std::function<void(const IngestProgress&)>;

struct SkippedEpisode {
  std::string bag;      // basename
  std::string episode;  // episode index, or "*" when the whole bag was unreadable
  std::string reason;   // the IngestError text
};

struct IngestReport {
  size_t bags_read = 0;
  size_t episodes_read = 0;  // every episode found, kept or not
  size_t episodes_kept = 0;
  size_t samples = 0;
  size_t steps_unsynced = 0;  // grid steps left out because a stream had no data in tolerance
  std::vector<SkippedEpisode> skipped;           // bad episodes (on_bad_episode = skip)
  std::vector<SkippedEpisode> dropped_failures;  // end marker said failure (drop_failed_episodes)
  std::vector<std::string> warnings;
  uint64_t bytes_read = 0;
  double seconds = 0.0;
  std::string summary() const;  // one line for logs
};

struct IngestResult {
  Dataset dataset;
  IngestReport report;
};

// Throws IngestError for bad input (or any bad episode with on_bad_episode = fail),
// std::invalid_argument for bad parameters, ftncfm::Cancelled when `cancel` is set.
IngestResult ingestBags(const IngestParams& params, const IngestProgressCallback& progress = {},
                        const CancelToken* cancel = nullptr);

}  // namespace ftncfm::ingest
