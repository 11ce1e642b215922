// ROS front of stage 2 (docs/counterexamples.md, "Node"): the RefineWeights action
// (~refine_weights) runs the ContrastJob on the action thread; the RenderCounterexample service
// (~render_counterexample) renders one sample's counterexample on a thread of its own; while a
// goal runs, each elite's original and counterexample go out on ~original and ~counterexample
// (sensor_msgs/Image, for rviz); the refined records are saved atomically and latched on ~records
// (InfluenceRecordArray, what distill_node's ~influence_records takes). Stage-1 records come from
// the goal's file or from the latest message on ~influence_records. Cancel writes nothing.
// Parameters: config/contrast.yaml.
#pragma once

#include <ftncfm_msgs/InfluenceRecordArray.h>
#include <ftncfm_msgs/RefineWeightsAction.h>
#include <ftncfm_msgs/RenderCounterexample.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <memory>
#include <mutex>
#include <string>

#include "ftncfm_contrast/contrast_job.h"
#include "ftncfm_ros/job_action_server.h"
#include "ftncfm_ros/latest_message.h"

namespace ftncfm::contrast {

struct ContrastNodeParams {
  // The defaults of every goal: paths, beta, templates, counterexamples per elite, ...
  ContrastJobParams defaults;
  double records_topic_timeout = 10.0;  // s a goal without influence_path waits for ~influence_records
  bool publish_images = true;           // ~original / ~counterexample while a goal runs

  // Reads the private parameters of nh; throws std::invalid_argument naming a bad one.
  static ContrastNodeParams loadFromROS(const ros::NodeHandle& nh);
};

// What a goal asks for on top of the node's defaults (no ROS I/O). Throws std::invalid_argument
// for a goal that cannot run (validate() included, except the stage-1 file when it comes from the
// topic).
ContrastJobParams contrastJobParams(const ftncfm_msgs::RefineWeightsGoal& goal,
                                    const ContrastJobParams& defaults);

class ContrastNode {
 public:
  ContrastNode(ros::NodeHandle& private_nh, ContrastNodeParams params);
  ~ContrastNode();

 private:
  ftncfm_msgs::RefineWeightsResult run(const ftncfm_msgs::RefineWeightsGoal& goal,
                                       const ProgressSink& progress, const CancelToken& cancel);
  bool render(ftncfm_msgs::RenderCounterexample::Request& request,
              ftncfm_msgs::RenderCounterexample::Response& response);

  ContrastNodeParams params_;
  ros::Publisher records_pub_, original_pub_, counterexample_pub_;
  ftncfm_ros::LatestMessage<ftncfm_msgs::InfluenceRecordArray> stage_one_;
  // The service runs on its own queue and thread, with its own job (its own GL context), so a
  // render neither blocks the callbacks nor shares a renderer with a running goal.
  ros::CallbackQueue render_queue_;
  ros::ServiceServer render_service_;
  std::unique_ptr<ros::AsyncSpinner> render_spinner_;
  std::unique_ptr<ContrastJob> render_job_;  // loaded at the first request
  ftncfm_ros::JobActionServer<ftncfm_msgs::RefineWeightsAction> server_;
};

}  // namespace ftncfm::contrast
