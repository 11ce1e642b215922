// policy_node: a checkpoint (full-data or coreset PolicyModel) run on live topics, as on a robot.
// It subscribes to the camera image (sensor_msgs/Image, rgb8 or bgr8, any size: the model resizes
// it to its input with the resize ingest made the training images with), the joint states
// (sensor_msgs/JointState, the state looked up by name in the checkpoint's state order) and the
// instruction (std_msgs/String, latched), and publishes the action as the recorder's /action
// (sensor_msgs/Joy, axes = the checkpoint's action space).
//
// lockstep (default; with sim_node): one action per observation stamp, stamped like it, as soon as
// that stamp's image and joint state (and the instruction) are in (ObservationAssembler). Not
// lockstep (a robot): at the control rate (the checkpoint's, or control_rate_hz) on the newest
// image and joint state, stamped with the time of acting.
//
// Inference runs on the callback thread (the node's one spinner thread), on purpose: the node has
// nothing else to do meanwhile; in lockstep the simulator waits for the action, so no observation
// waits behind it, and acting in arrival order keeps the run deterministic. A robot needs the
// action within the control period: the node warns (throttled) when inference took longer.
// Parameters: config/policy_node.yaml; docs/closed_loop.md.
#pragma once

#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/String.h>

#include <string>

#include "ftncfm_models/observation_assembler.h"
#include "ftncfm_models/policy_model.h"

namespace ftncfm::models {

struct PolicyNodeParams {
  std::string checkpoint;  // required
  std::string image_topic = "/camera/image_raw";
  std::string joint_states_topic = "/joint_states";
  std::string instruction_topic = "/instruction";
  std::string action_topic = "/action";
  bool lockstep = true;
  double control_rate_hz = 0.0;  // not lockstep: 0 = the checkpoint's control rate
  int threads = 1;               // torch intra-op threads (process-wide)
  int max_pending = 16;          // unmatched images / joint states kept per stream
  // Reads the private parameters of nh; throws std::invalid_argument naming a bad one.
  static PolicyNodeParams loadFromROS(const ros::NodeHandle& nh);
};

// sensor_msgs/Image (rgb8 or bgr8, any row step) as an ftncfm::Image (rgb). Throws
// std::invalid_argument naming the encoding or the size that does not fit.
Image imageFromRos(const sensor_msgs::Image& msg);

class PolicyNode {
 public:
  // Loads the checkpoint (throws std::runtime_error naming the file on a bad one).
  PolicyNode(ros::NodeHandle& nh, const PolicyNodeParams& params);

  size_t actionsPublished() const { return actions_published_; }

 private:
  void onImage(const sensor_msgs::Image::ConstPtr& msg);
  void onJointState(const sensor_msgs::JointState::ConstPtr& msg);
  void onInstruction(const std_msgs::String::ConstPtr& msg);
  void actOnComplete();
  void act(const StampedObservation& observation, const ros::Time& stamp);

  PolicyNodeParams params_;
  PolicyModel model_;
  ObservationAssembler assembler_;
  double control_period_s_;
  ros::Publisher action_;
  ros::Subscriber image_, joint_states_, instruction_;
  ros::Timer timer_;  // not lockstep
  size_t actions_published_ = 0;
};

}  // namespace ftncfm::models
