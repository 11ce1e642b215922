// Who holds which shard: hands out shards to workers, takes heartbeats, returns the shards of
// workers that went silent, and accepts exactly one result per shard. ROS-free (times are plain
// seconds on any monotonic clock), so the fault handling is tested without nodes.
#pragma once

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace ftncfm {

// Seconds on the monotonic clock: the time base the scheduler's callers pass in.
inline double monotonicSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

class ShardScheduler {
 public:
  // heartbeat_timeout: seconds without a heartbeat (or assignment) after which a held shard is
  // taken back and given to the next worker that asks.
  ShardScheduler(size_t shards, double heartbeat_timeout);

  // The lowest free shard for `worker`, or none (all held or done). A worker that asks while it
  // still holds a shard has evidently given it up (it failed or restarted): that shard is freed
  // first, and given to this worker again only when every live worker has given it up.
  std::optional<uint32_t> assign(const std::string& worker, double now);
  // Any heartbeat keeps every shard of that worker alive.
  void heartbeat(const std::string& worker, double now);
  // Frees the shards whose holder was silent for longer than the timeout; returns them.
  std::vector<uint32_t> expire(double now);
  // The first result of a shard is accepted (true), from whichever worker, even one whose shard was
  // reassigned meanwhile (its scores are the same); later results of that shard are refused.
  // Throws std::out_of_range for an unknown shard.
  bool complete(uint32_t shard, const std::string& worker);

  bool done() const { return completed_ == state_.size(); }
  size_t completedCount() const { return completed_; }
  size_t shardCount() const { return state_.size(); }
  size_t reassignments() const { return reassignments_; }
  bool isComplete(uint32_t shard) const;
  // Every worker the shard was given to, in order, and the one whose result was accepted.
  const std::vector<std::string>& attempts(uint32_t shard) const;
  const std::string& scoredBy(uint32_t shard) const;
  // Workers seen (assignment or heartbeat) within the timeout.
  size_t liveWorkers(double now) const;

 private:
  struct ShardState {
    std::string holder;  // "" = free
    bool complete = false;
    std::vector<std::string> attempts;
    std::vector<std::string> given_up_by;  // workers that asked again while holding it
    std::string scored_by;
  };
  static bool gaveUp(const ShardState& shard, const std::string& worker);
  const ShardState& at(uint32_t shard) const;

  std::vector<ShardState> state_;
  std::map<std::string, double> last_seen_;
  double timeout_;
  size_t completed_ = 0;
  size_t reassignments_ = 0;
};

}  // namespace ftncfm
