#include "ftncfm_ros/status_diagnostics.h"

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <diagnostic_updater/diagnostic_updater.h>
#include <ftncfm_msgs/PipelineStatus.h>

#include <cmath>

namespace ftncfm_ros {

namespace {

const char* stateName(uint8_t state) {
  switch (state) {
    case ftncfm_msgs::PipelineStatus::IDLE: return "idle";
    case ftncfm_msgs::PipelineStatus::RUNNING: return "running";
    case ftncfm_msgs::PipelineStatus::SUCCEEDED: return "succeeded";
    case ftncfm_msgs::PipelineStatus::FAILED: return "failed";
    case ftncfm_msgs::PipelineStatus::CANCELLED: return "cancelled";
    default: return "unknown";
  }
}

}  // namespace

void describeStatus(const StatusSnapshot& snapshot, diagnostic_updater::DiagnosticStatusWrapper& out) {
  using diagnostic_msgs::DiagnosticStatus;
  const ftncfm::Progress& p = snapshot.progress;
  std::string summary = stateName(snapshot.state);
  if (!p.stage.empty()) summary += " (" + p.stage + ")";
  if (!snapshot.message.empty()) summary += ": " + snapshot.message;
  const uint8_t level = snapshot.state == ftncfm_msgs::PipelineStatus::FAILED ? DiagnosticStatus::ERROR
                        : snapshot.state == ftncfm_msgs::PipelineStatus::CANCELLED
                            ? DiagnosticStatus::WARN
                            : DiagnosticStatus::OK;
  out.summary(level, summary);
  out.add("state", stateName(snapshot.state));
  out.add("stage", p.stage);
  out.add("done", p.done);
  out.add("total", p.total);
  out.add("fraction", p.total > 0 ? static_cast<double>(p.done) / p.total : 0.0);
  out.add("loss", std::isnan(p.loss) ? std::string("n/a") : std::to_string(p.loss));
  out.add("eta_s", p.eta_seconds);
  out.add("message", snapshot.message);
  out.add("last error", snapshot.last_error.empty() ? std::string("none") : snapshot.last_error);
}

// One Updater per process (one hardware id, one set of tasks on /diagnostics), kept alive by the
// StatusDiagnostics that use it. A 1 Hz wall timer republishes, so a stalled job stays visible
// and sim time (/clock) that stopped does not stop diagnostics.
class ProcessDiagnostics {
 public:
  static std::shared_ptr<ProcessDiagnostics> get() {
    static std::mutex mutex;
    static std::weak_ptr<ProcessDiagnostics> instance;
    std::lock_guard<std::mutex> lock(mutex);
    std::shared_ptr<ProcessDiagnostics> shared = instance.lock();
    if (!shared) {
      shared = std::make_shared<ProcessDiagnostics>();
      instance = shared;
    }
    return shared;
  }

  ProcessDiagnostics() {
    updater_.setHardwareID(ros::this_node::getName());
    timer_ = ros::NodeHandle().createWallTimer(ros::WallDuration(1.0),
                                               [this](const ros::WallTimerEvent&) { publish(); });
  }

  diagnostic_updater::Updater& updater() { return updater_; }

  // force_update keeps unsynchronized state (its next time), and jobs call it from their threads.
  void publish() {
    std::lock_guard<std::mutex> lock(publish_mutex_);
    updater_.force_update();
  }

 private:
  diagnostic_updater::Updater updater_;
  ros::WallTimer timer_;
  std::mutex publish_mutex_;
};

StatusDiagnostics::StatusDiagnostics(const std::string& task_name)
    : shared_(std::make_shared<Shared>()), process_(ProcessDiagnostics::get()), task_name_(task_name) {
  std::shared_ptr<Shared> shared = shared_;
  process_->updater().add(task_name_, [shared](diagnostic_updater::DiagnosticStatusWrapper& out) {
    StatusSnapshot snapshot;
    {
      std::lock_guard<std::mutex> lock(shared->mutex);
      snapshot = shared->snapshot;
    }
    describeStatus(snapshot, out);
  });
}

StatusDiagnostics::~StatusDiagnostics() { process_->updater().removeByName(task_name_); }

void StatusDiagnostics::update(uint8_t state, const ftncfm::Progress& progress,
                               const std::string& message) {
  bool changed;
  {
    std::lock_guard<std::mutex> lock(shared_->mutex);
    StatusSnapshot& snapshot = shared_->snapshot;
    changed = snapshot.state != state || snapshot.progress.stage != progress.stage;
    snapshot.state = state;
    snapshot.progress = progress;
    snapshot.message = message;
    if (state == ftncfm_msgs::PipelineStatus::FAILED) snapshot.last_error = message;
  }
  if (changed) process_->publish();
}

}  // namespace ftncfm_ros
