// ROS front of training: the TrainPolicy action (~train_policy). The job (runTrainingJob) runs on
// the action thread; every log step is published as a stamped ftncfm_msgs/TrainingProgress on
// ~training_progress and printed. Cancel (preempt) writes the training state, so a later goal with
// resume_from = that state continues exactly. Parameters: config/train.yaml; docs/models.md.
#pragma once

#include <ftncfm_msgs/TrainPolicyAction.h>
#include <ros/ros.h>

#include "ftncfm_models/training_job.h"
#include "ftncfm_ros/job_action_server.h"

namespace ftncfm::models {

struct TrainNodeParams {
  // Every ftncfm_train option under its name (trainingOptionNames(), e.g. max_steps, d_model);
  // a goal field left 0 falls back to these.
  TrainingRunOptions defaults;

  // Reads the private parameters of nh; throws std::invalid_argument naming a bad one.
  static TrainNodeParams loadFromROS(const ros::NodeHandle& nh);
};

// What a goal asks for, on top of the node's defaults (no ROS I/O; throws on bad fields).
TrainingJobSpec trainingJobSpec(const ftncfm_msgs::TrainPolicyGoal& goal,
                                const TrainingRunOptions& defaults);

class TrainNode {
 public:
  TrainNode(ros::NodeHandle& private_nh, TrainNodeParams params);

 private:
  ftncfm_msgs::TrainPolicyResult run(const ftncfm_msgs::TrainPolicyGoal& goal,
                                     const ProgressSink& progress, const CancelToken& cancel);

  TrainNodeParams params_;
  ros::Publisher progress_pub_;
  ftncfm_ros::JobActionServer<ftncfm_msgs::TrainPolicyAction> server_;
};

}  // namespace ftncfm::models
