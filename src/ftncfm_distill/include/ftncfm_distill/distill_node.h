// ROS front of stage 3: the Distill action (~distill). The coreset job (runCoresetJob) runs on the
// action thread; every NCFM iteration is published as a stamped ftncfm_msgs/DistillProgress on
// ~distill_progress (loss and psi's frequency statistics, for rqt_plot) and the stages and
// iterations go out as action feedback. Weights come from a file or, with use_weights_topic, from
// the latest InfluenceRecordArray on ~influence_records (the stage-1 coordinator's latched
// ~records), whose durable copy is written into the output folder before the work. Cancel leaves
// the NCFM checkpoint of the last whole iteration and no coreset. Parameters: config/distill.yaml;
// docs/distill.md.
#pragma once

#include <ftncfm_msgs/DistillAction.h>
#include <ftncfm_msgs/InfluenceRecordArray.h>
#include <ros/ros.h>

#include <memory>
#include <string>

#include "ftncfm_distill/coreset_job.h"
#include "ftncfm_distill/distill_task_coordinator.h"
#include "ftncfm_ros/job_action_server.h"
#include "ftncfm_ros/latest_message.h"

namespace ftncfm {
namespace distill {

struct DistillNodeParams {
  // Every ftncfm_distill option under its name (coresetOptionNames(): method, ratio, frequencies,
  // ...) and the default guide checkpoint (guide_path); a goal field left empty / 0 falls back
  // to these.
  CoresetJobSpec defaults;
  // How long a use_weights_topic goal waits for the first InfluenceRecordArray, seconds.
  double weights_topic_timeout = 10.0;
  // Tasks go to distill_worker nodes (needs defaults.params.independent_tasks).
  bool distill_workers = false;
  DistillTaskCoordinatorParams coordinator;

  // Reads the private parameters of nh; throws std::invalid_argument naming a bad one.
  static DistillNodeParams loadFromROS(const ros::NodeHandle& nh);
};

// The file the weights of ~influence_records are copied to, in the goal's output folder.
constexpr const char* kTopicWeightsFile = "weights_from_topic.json";

// What a goal asks for on top of the node's defaults (no ROS I/O). Throws std::invalid_argument
// with the reason for a goal that cannot run (validate(spec) included; the weights file of
// use_weights_topic is checked once the copy is written).
CoresetJobSpec distillJobSpec(const ftncfm_msgs::DistillGoal& goal, const CoresetJobSpec& defaults);

class DistillNode {
 public:
  DistillNode(ros::NodeHandle& private_nh, DistillNodeParams params);

 private:
  ftncfm_msgs::DistillResult run(const ftncfm_msgs::DistillGoal& goal, const ProgressSink& progress,
                                 const CancelToken& cancel);
  // Writes the latest records as an influence results file at `path`, waiting up to
  // weights_topic_timeout for the first; throws when none came.
  void writeTopicWeights(const std::string& path, const CancelToken& cancel);

  DistillNodeParams params_;
  ros::Publisher progress_pub_;
  ftncfm_ros::LatestMessage<ftncfm_msgs::InfluenceRecordArray> records_;
  std::unique_ptr<DistillTaskCoordinator> coordinator_;  // distill_workers only
  ftncfm_ros::JobActionServer<ftncfm_msgs::DistillAction> server_;
};

}  // namespace distill
}  // namespace ftncfm
