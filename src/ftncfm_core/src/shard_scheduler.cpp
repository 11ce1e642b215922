#include "ftncfm_core/shard_scheduler.h"

#include <stdexcept>

namespace ftncfm {

ShardScheduler::ShardScheduler(size_t shards, double heartbeat_timeout)
    : state_(shards), timeout_(heartbeat_timeout) {
  if (!(heartbeat_timeout > 0)) throw std::invalid_argument("heartbeat_timeout must be positive");
}

std::optional<uint32_t> ShardScheduler::assign(const std::string& worker, double now) {
  last_seen_[worker] = now;
  for (auto& shard : state_) {
    if (shard.complete || shard.holder != worker) continue;
    shard.holder.clear();
    if (!gaveUp(shard, worker)) shard.given_up_by.push_back(worker);
  }
  // A shard this worker gave up goes to it again only when every live worker gave it up: a
  // worker that fails every shard (a full disk) would otherwise take the lowest shard back each
  // time it asks and starve the job, while a lone worker still retries.
  const auto everyLiveWorkerGaveUp = [&](const ShardState& shard) {
    for (const auto& [other, seen] : last_seen_) {
      if (now - seen <= timeout_ && !gaveUp(shard, other)) return false;
    }
    return true;
  };
  // First the free shards this worker has not given up, then those it may retry.
  for (const bool retry : {false, true}) {
    for (size_t i = 0; i < state_.size(); ++i) {
      ShardState& shard = state_[i];
      if (shard.complete || !shard.holder.empty() || gaveUp(shard, worker) != retry) continue;
      if (retry && !everyLiveWorkerGaveUp(shard)) continue;
      if (!shard.attempts.empty()) ++reassignments_;
      shard.holder = worker;
      shard.attempts.push_back(worker);
      return static_cast<uint32_t>(i);
    }
  }
  return std::nullopt;
}

bool ShardScheduler::gaveUp(const ShardState& shard, const std::string& worker) {
  for (const auto& w : shard.given_up_by) {
    if (w == worker) return true;
  }
  return false;
}

void ShardScheduler::heartbeat(const std::string& worker, double now) { last_seen_[worker] = now; }

std::vector<uint32_t> ShardScheduler::expire(double now) {
  std::vector<uint32_t> freed;
  for (size_t i = 0; i < state_.size(); ++i) {
    ShardState& shard = state_[i];
    if (shard.complete || shard.holder.empty()) continue;
    const auto seen = last_seen_.find(shard.holder);
    if (seen == last_seen_.end() || now - seen->second > timeout_) {
      shard.holder.clear();
      freed.push_back(static_cast<uint32_t>(i));
    }
  }
  return freed;
}

bool ShardScheduler::complete(uint32_t shard, const std::string& worker) {
  if (shard >= state_.size()) {
    throw std::out_of_range("shard " + std::to_string(shard) + " does not exist (" +
                            std::to_string(state_.size()) + " shards)");
  }
  ShardState& s = state_[shard];
  if (s.complete) return false;
  s.complete = true;
  s.holder.clear();
  s.scored_by = worker;
  ++completed_;
  return true;
}

const ShardScheduler::ShardState& ShardScheduler::at(uint32_t shard) const {
  if (shard >= state_.size()) {
    throw std::out_of_range("shard " + std::to_string(shard) + " does not exist");
  }
  return state_[shard];
}

bool ShardScheduler::isComplete(uint32_t shard) const { return at(shard).complete; }
const std::vector<std::string>& ShardScheduler::attempts(uint32_t shard) const {
  return at(shard).attempts;
}
const std::string& ShardScheduler::scoredBy(uint32_t shard) const { return at(shard).scored_by; }

size_t ShardScheduler::liveWorkers(double now) const {
  size_t live = 0;
  for (const auto& [worker, seen] : last_seen_) {
    if (now - seen <= timeout_) ++live;
  }
  return live;
}

}  // namespace ftncfm
