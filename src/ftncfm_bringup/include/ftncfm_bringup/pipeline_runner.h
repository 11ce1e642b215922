// pipeline_node's work: drives every stage node through its action in the order of
// pipelineStages(), skipping a stage whose record says its output is complete and current
// (stage_record.h), reporting each stage on the latched, stamped ~status (PipelineStatus) and the
// terminal, and latching SUCCEEDED with the output paths (JSON) at the end. The stage results
// travel the way the design says: stage-1 records from the coordinator's ~records to
// contrast_node, refined weights from contrast_node's ~records to distill_node (remapped in
// distill.launch) whenever the upstream stage ran in this run; the files are the durable copy a
// resumed run starts from.
#pragma once

#include <ros/ros.h>

#include <map>
#include <set>
#include <string>

#include "ftncfm_bringup/pipeline_plan.h"
#include "ftncfm_bringup/stage_record.h"
#include "ftncfm_ros/status_publisher.h"

namespace ftncfm::bringup {

// Fully qualified action names of the stage nodes.
struct StageActions {
  std::string record = "/record_demos/record_demos";
  std::string ingest = "/ingest/ingest_bags";
  std::string train = "/train_node/train_policy";
  std::string influence = "/influence_coordinator/score_influence";
  std::string contrast = "/contrast_node/refine_weights";
  std::string distill = "/distill_node/distill";
  double server_timeout_s = 60.0;  // waiting for a stage node to come up
};

struct PipelineOutcome {
  std::map<std::string, std::string> outputs;  // what -> path
  std::set<std::string> stages_run, stages_skipped;
  std::string table;  // the final results table ("" without evaluation)
};

class PipelineRunner {
 public:
  PipelineRunner(ros::NodeHandle& private_nh, PipelineOptions options, StageActions actions);
  // Runs (or resumes) the pipeline; throws std::runtime_error naming the stage that failed (its
  // status is FAILED with the error). Cancelled by ros::shutdown() between and within stages.
  PipelineOutcome run();

 private:
  // Runs `work` unless the stage is current; afterwards records `outputs` (computed by `outputs`
  // after `work`, since some are known only then).
  void stage(const std::string& name, const StageKey& key,
             const std::function<void()>& work,
             const std::function<std::vector<std::string>()>& outputs);
  void announce(const std::string& name, const std::string& text);

  ros::NodeHandle nh_;
  PipelineOptions options_;
  StageActions actions_;
  PipelineLayout layout_;
  ftncfm_ros::StatusPublisher status_;
  std::vector<std::string> stages_;
  size_t stage_index_ = 0;
  PipelineOutcome outcome_;
};

}  // namespace ftncfm::bringup
