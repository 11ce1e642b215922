// diagnostic_updater for every long-running node (docs/plotting.md, "Diagnostics"): each
// StatusPublisher reports its state, stage, progress and last error as one task of a single
// /diagnostics publisher per process, so no node writes diagnostics code of its own.
#pragma once

#include <diagnostic_updater/DiagnosticStatusWrapper.h>

#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "ftncfm_core/progress.h"

namespace ftncfm_ros {

// What a status topic said last; last_error survives later states, so a node that recovered still
// shows why its previous job failed.
struct StatusSnapshot {
  uint8_t state = 0;  // ftncfm_msgs::PipelineStatus::IDLE .. CANCELLED
  ftncfm::Progress progress;
  std::string message;
  std::string last_error;
};

// Fills one diagnostic status: level OK (idle, running, succeeded), WARN (cancelled), ERROR
// (failed); keys state, stage, done, total, fraction, loss, eta_s, message, last error.
void describeStatus(const StatusSnapshot& snapshot, diagnostic_updater::DiagnosticStatusWrapper& out);

class ProcessDiagnostics;  // the process's one diagnostic_updater::Updater and its 1 Hz timer

// One diagnostic task named `task_name`; update() stores the snapshot and publishes at once when the
// state changed (a failure is seen without waiting for the next period).
class StatusDiagnostics {
 public:
  explicit StatusDiagnostics(const std::string& task_name);
  ~StatusDiagnostics();
  StatusDiagnostics(const StatusDiagnostics&) = delete;
  StatusDiagnostics& operator=(const StatusDiagnostics&) = delete;

  void update(uint8_t state, const ftncfm::Progress& progress, const std::string& message);

 private:
  struct Shared {
    std::mutex mutex;
    StatusSnapshot snapshot;
  };
  std::shared_ptr<Shared> shared_;  // read by the updater's task, which may outlive a call
  std::shared_ptr<ProcessDiagnostics> process_;
  std::string task_name_;
};

}  // namespace ftncfm_ros
