// What a status looks like on /diagnostics: the level follows the state, the keys carry stage,
// progress and the last error, which outlives a later success.
#include <gtest/gtest.h>

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <ftncfm_msgs/PipelineStatus.h>

#include <map>
#include <string>

#include "ftncfm_ros/status_diagnostics.h"

namespace {

using diagnostic_msgs::DiagnosticStatus;
using ftncfm_msgs::PipelineStatus;

std::map<std::string, std::string> keys(const diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::map<std::string, std::string> out;
  for (const auto& kv : status.values) out[kv.key] = kv.value;
  return out;
}

ftncfm_ros::StatusSnapshot snapshot(uint8_t state, const std::string& message,
                                    const std::string& last_error = "") {
  ftncfm_ros::StatusSnapshot s;
  s.state = state;
  s.progress.stage = "scoring";
  s.progress.done = 3;
  s.progress.total = 12;
  s.progress.eta_seconds = 4.5;
  s.message = message;
  s.last_error = last_error;
  return s;
}

TEST(StatusDiagnostics, RunningIsOkWithStageAndProgress) {
  diagnostic_updater::DiagnosticStatusWrapper out;
  ftncfm_ros::describeStatus(snapshot(PipelineStatus::RUNNING, "shard 3"), out);
  EXPECT_EQ(out.level, DiagnosticStatus::OK);
  EXPECT_EQ(out.message, "running (scoring): shard 3");
  const auto k = keys(out);
  EXPECT_EQ(k.at("state"), "running");
  EXPECT_EQ(k.at("stage"), "scoring");
  EXPECT_EQ(k.at("done"), "3");
  EXPECT_EQ(k.at("total"), "12");
  EXPECT_DOUBLE_EQ(std::stod(k.at("fraction")), 0.25);
  EXPECT_DOUBLE_EQ(std::stod(k.at("eta_s")), 4.5);
  EXPECT_EQ(k.at("loss"), "n/a");
  EXPECT_EQ(k.at("last error"), "none");
}

TEST(StatusDiagnostics, LevelFollowsTheState) {
  diagnostic_updater::DiagnosticStatusWrapper failed, cancelled, succeeded;
  ftncfm_ros::describeStatus(snapshot(PipelineStatus::FAILED, "LiSSA diverged", "LiSSA diverged"),
                             failed);
  ftncfm_ros::describeStatus(snapshot(PipelineStatus::CANCELLED, "cancelled"), cancelled);
  ftncfm_ros::describeStatus(snapshot(PipelineStatus::SUCCEEDED, "done", "LiSSA diverged"),
                             succeeded);
  EXPECT_EQ(failed.level, DiagnosticStatus::ERROR);
  EXPECT_EQ(cancelled.level, DiagnosticStatus::WARN);
  EXPECT_EQ(succeeded.level, DiagnosticStatus::OK);
  EXPECT_EQ(keys(failed).at("last error"), "LiSSA diverged");
  // A later success still shows why the previous job failed.
  EXPECT_EQ(keys(succeeded).at("last error"), "LiSSA diverged");
}

TEST(StatusDiagnostics, KnownLossIsANumber) {
  auto s = snapshot(PipelineStatus::RUNNING, "");
  s.progress.loss = 0.125;
  diagnostic_updater::DiagnosticStatusWrapper out;
  ftncfm_ros::describeStatus(s, out);
  EXPECT_DOUBLE_EQ(std::stod(keys(out).at("loss")), 0.125);
  EXPECT_EQ(out.message, "running (scoring)");
}

}  // namespace
