// Progress reporting and cancellation for long jobs, without ROS: libraries take a ProgressSink and a
// CancelToken; nodes forward progress to action feedback and status topics.
#pragma once

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>

namespace ftncfm {

struct Progress {
  std::string stage;
  uint64_t done = 0;
  uint64_t total = 0;  // 0 = unknown
  double loss = std::numeric_limits<double>::quiet_NaN();
  double eta_seconds = -1.0;  // negative = unknown
};

using ProgressSink = std::function<void(const Progress&)>;

// Thrown by a library when its CancelToken was set; nothing half-written must remain.
struct Cancelled : std::runtime_error {
  Cancelled() : std::runtime_error("cancelled") {}
};

class CancelToken {
 public:
  void cancel() { cancelled_ = true; }
  bool cancelled() const { return cancelled_; }
  void throwIfCancelled() const {
    if (cancelled_) throw Cancelled();
  }

 private:
  std::atomic<bool> cancelled_{false};
};

// Estimates the remaining time of a stage from its mean rate so far.
class EtaEstimator {
 public:
  void start() { start_ = Clock::now(); }
  double etaSeconds(uint64_t done, uint64_t total) const {
    if (done == 0 || total == 0 || done > total) return -1.0;
    const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
    return elapsed / static_cast<double>(done) * static_cast<double>(total - done);
  }

 private:
  using Clock = std::chrono::steady_clock;
  Clock::time_point start_ = Clock::now();
};

}  // namespace ftncfm
