#include "ftncfm_models/policy_node.h"

#include <sensor_msgs/Joy.h>

#include <chrono>
#include <stdexcept>

#include "ftncfm_ros/parameter.h"

namespace ftncfm::models {

PolicyNodeParams PolicyNodeParams::loadFromROS(const ros::NodeHandle& nh) {
  using ftncfm_ros::getParam;
  PolicyNodeParams p;
  p.checkpoint = getParam(nh, "checkpoint", p.checkpoint);
  if (p.checkpoint.empty())
    throw std::invalid_argument("parameter " + nh.resolveName("checkpoint") +
                                " is required (a PolicyModel checkpoint)");
  p.image_topic = getParam(nh, "image_topic", p.image_topic);
  p.joint_states_topic = getParam(nh, "joint_states_topic", p.joint_states_topic);
  p.instruction_topic = getParam(nh, "instruction_topic", p.instruction_topic);
  p.action_topic = getParam(nh, "action_topic", p.action_topic);
  p.lockstep = getParam(nh, "lockstep", p.lockstep);
  p.control_rate_hz = getParam(nh, "control_rate_hz", p.control_rate_hz);
  if (p.control_rate_hz < 0)
    throw std::invalid_argument("parameter " + nh.resolveName("control_rate_hz") +
                                " must be >= 0 (0 = the checkpoint's rate)");
  p.threads = ftncfm_ros::getPositiveParam(nh, "threads", p.threads);
  p.max_pending = ftncfm_ros::getPositiveParam(nh, "max_pending", p.max_pending);
  return p;
}

Image imageFromRos(const sensor_msgs::Image& msg) {
  const bool rgb = msg.encoding == "rgb8", bgr = msg.encoding == "bgr8";
  if (!rgb && !bgr)
    throw std::invalid_argument("image encoding '" + msg.encoding + "' (expected rgb8 or bgr8)");
  const size_t row = static_cast<size_t>(msg.width) * 3;
  if (msg.width == 0 || msg.height == 0 || msg.step < row ||
      msg.data.size() < static_cast<size_t>(msg.step) * msg.height)
    throw std::invalid_argument("image of " + std::to_string(msg.width) + "x" +
                                std::to_string(msg.height) + " with step " +
                                std::to_string(msg.step) + " has " +
                                std::to_string(msg.data.size()) + " bytes");
  Image image;
  image.width = static_cast<int>(msg.width);
  image.height = static_cast<int>(msg.height);
  image.rgb.resize(row * msg.height);
  for (size_t y = 0; y < msg.height; ++y) {
    const uint8_t* in = msg.data.data() + y * msg.step;
    uint8_t* out = image.rgb.data() + y * row;
    if (rgb) {
      std::copy(in, in + row, out);
    } else {
      for (size_t x = 0; x < row; x += 3) {
        out[x] = in[x + 2];
        out[x + 1] = in[x + 1];
        out[x + 2] = in[x];
      }
    }
  }
  return image;
}

PolicyNode::PolicyNode(ros::NodeHandle& nh, const PolicyNodeParams& params)
    : params_(params),
      model_(PolicyModel::load(params.checkpoint)),
      assembler_(model_.metadata().state_names, static_cast<size_t>(params.max_pending)) {
  setTorchThreads(params_.threads);
  const double rate =
      params_.control_rate_hz > 0 ? params_.control_rate_hz : model_.metadata().control_rate_hz;
  if (!(rate > 0))
    throw std::invalid_argument(params_.checkpoint +
                                " records no control rate: set the control_rate_hz parameter");
  control_period_s_ = 1.0 / rate;
  action_ = nh.advertise<sensor_msgs::Joy>(params_.action_topic, 10);
  image_ = nh.subscribe(params_.image_topic, 4, &PolicyNode::onImage, this);
  joint_states_ = nh.subscribe(params_.joint_states_topic, 4, &PolicyNode::onJointState, this);
  instruction_ = nh.subscribe(params_.instruction_topic, 1, &PolicyNode::onInstruction, this);
  if (!params_.lockstep) {
    timer_ = nh.createTimer(ros::Duration(control_period_s_), [this](const ros::TimerEvent&) {
      if (const auto observation = assembler_.latest()) act(*observation, ros::Time::now());
    });
  }
}

void PolicyNode::onImage(const sensor_msgs::Image::ConstPtr& msg) {
  try {
    assembler_.addImage(msg->header.stamp.toNSec(), imageFromRos(*msg));
  } catch (const std::invalid_argument& err) {
    ROS_ERROR_STREAM_THROTTLE(5.0, "policy_node: " << image_.getTopic() << ": " << err.what());
    return;
  }
  actOnComplete();
}

void PolicyNode::onJointState(const sensor_msgs::JointState::ConstPtr& msg) {
  try {
    assembler_.addJointState(msg->header.stamp.toNSec(), msg->name, msg->position);
  } catch (const std::invalid_argument& err) {
    ROS_ERROR_STREAM_THROTTLE(5.0,
                              "policy_node: " << joint_states_.getTopic() << ": " << err.what());
    return;
  }
  actOnComplete();
}

void PolicyNode::onInstruction(const std_msgs::String::ConstPtr& msg) {
  assembler_.setInstruction(msg->data);
  actOnComplete();
}

void PolicyNode::actOnComplete() {
  if (!params_.lockstep) return;
  while (const auto observation = assembler_.takeComplete()) {
    ros::Time stamp;
    stamp.fromNSec(observation->stamp_ns);
    act(*observation, stamp);
  }
}

void PolicyNode::act(const StampedObservation& observation, const ros::Time& stamp) {
  const auto start = std::chrono::steady_clock::now();
  sensor_msgs::Joy msg;
  msg.header.stamp = stamp;
  msg.header.frame_id = "world";  // the recorder's /action frame
  msg.axes = model_.act(observation.observation);
  action_.publish(msg);
  ++actions_published_;
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (took > control_period_s_)
    ROS_WARN_STREAM_THROTTLE(10.0, "policy_node: inference took " << took << " s, longer than the "
                                   << control_period_s_ << " s control period");
}

}  // namespace ftncfm::models
