#include "ftncfm_sim/sim_node.h"

#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Image.h>

#include <chrono>
#include <fstream>
#include <iterator>
#include <memory>
#include <stdexcept>

#include "ftncfm_core/bag_layout.h"
#include "ftncfm_ros/conversions.h"
#include "ftncfm_ros/parameter.h"
#include "ftncfm_sim/episode_run.h"
#include "ftncfm_sim/sim_messages.h"
#include "ftncfm_sim/step_trace.h"

namespace ftncfm {
namespace sim {

namespace {

// Evaluation seeds (>= 1e9) can exceed a 32-bit ROS int parameter: read them as int or text.
uint64_t seedParam(const ros::NodeHandle& nh, const std::string& name, uint64_t fallback) {
  XmlRpc::XmlRpcValue value;
  if (!nh.getParam(name, value)) return fallback;
  const std::vector<std::string> texts = ftncfm_ros::parameterTexts(value, nh.resolveName(name));
  try {
    if (texts.size() != 1 || texts[0].empty() || texts[0][0] == '-') throw std::invalid_argument("");
    size_t used = 0;
    const uint64_t seed = std::stoull(texts[0], &used);
    if (used != texts[0].size()) throw std::invalid_argument("");
    return seed;
  } catch (const std::exception&) {
    throw std::invalid_argument("parameter " + nh.resolveName(name) +
                                " must be a non-negative integer (int or text)");
  }
}

// How many early actions (stamps not yet reached) lockstep keeps; a policy is never that far ahead.
constexpr size_t kMaxPendingActions = 64;

}  // namespace

SimNodeParams SimNodeParams::loadFromROS(const ros::NodeHandle& nh) {
  using ftncfm_ros::getParam;
  using ftncfm_ros::getPositiveParam;
  SimNodeParams p;
  p.task = getParam(nh, "task", p.task);
  findTask(p.task);  // throws listing the task names
  p.seed = seedParam(nh, "seed", p.seed);
  p.max_steps = getParam(nh, "max_steps", p.max_steps);
  if (p.max_steps < 0)
    throw std::invalid_argument("parameter " + nh.resolveName("max_steps") +
                                " must be >= 0 (0 = the task's cap)");
  p.render.width = getPositiveParam(nh, "image_width", p.render.width);
  p.render.height = getPositiveParam(nh, "image_height", p.render.height);
  p.render.backend = getParam(nh, "render_backend", p.render.backend);
  if (p.render.backend == "none")
    throw std::invalid_argument("parameter " + nh.resolveName("render_backend") +
                                " cannot be none: the policy needs camera images");
  p.lockstep = getParam(nh, "lockstep", p.lockstep);
  p.start_time_s = getPositiveParam(nh, "start_time", p.start_time_s);
  p.action_timeout_s = getPositiveParam(nh, "action_timeout", p.action_timeout_s);
  p.connect_timeout_s = getPositiveParam(nh, "connect_timeout", p.connect_timeout_s);
  p.real_time_factor = getPositiveParam(nh, "real_time_factor", p.real_time_factor);
  p.policy_name = getParam(nh, "policy_name", p.policy_name);
  p.trace_csv = getParam(nh, "trace_csv", p.trace_csv);
  p.results_jsonl = getParam(nh, "results_jsonl", p.results_jsonl);
  p.exit_when_done = getParam(nh, "exit_when_done", p.exit_when_done);
  return p;
}

SimNode::SimNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const SimNodeParams& params)
    : params_(params) {
  clock_ = nh.advertise<rosgraph_msgs::Clock>("/clock", 1);
  image_ = nh.advertise<sensor_msgs::Image>(bag_layout::kImageTopic, 1);
  camera_info_ = nh.advertise<sensor_msgs::CameraInfo>(bag_layout::kCameraInfoTopic, 1);
  joint_states_ = nh.advertise<sensor_msgs::JointState>(bag_layout::kJointStatesTopic, 1);
  ee_pose_ = nh.advertise<geometry_msgs::PoseStamped>(bag_layout::kEndEffectorPoseTopic, 1);
  tf_ = nh.advertise<tf2_msgs::TFMessage>(bag_layout::kTfTopic, 10);
  instruction_ = nh.advertise<std_msgs::String>(bag_layout::kInstructionTopic, 1, true);
  task_ = nh.advertise<std_msgs::String>(bag_layout::kTaskTopic, 1, true);
  scene_spec_ = nh.advertise<std_msgs::String>(bag_layout::kSceneSpecTopic, 1, true);
  episode_ = nh.advertise<std_msgs::String>(bag_layout::kEpisodeTopic, 10, true);
  result_ = private_nh.advertise<std_msgs::String>("result", 1, true);
  action_ = nh.subscribe(bag_layout::kActionTopic, 10, &SimNode::onAction, this);
}

void SimNode::onAction(const sensor_msgs::Joy::ConstPtr& msg) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (params_.lockstep) {
      actions_[msg->header.stamp.toNSec()] = msg->axes;
      while (actions_.size() > kMaxPendingActions) actions_.erase(actions_.begin());
    } else {
      latest_action_ = msg->axes;
    }
  }
  action_arrived_.notify_all();
}

void SimNode::waitForPolicy() {
  const auto connected = [this] {
    return image_.getNumSubscribers() > 0 && joint_states_.getNumSubscribers() > 0 &&
           instruction_.getNumSubscribers() > 0 && action_.getNumPublishers() > 0;
  };
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(params_.connect_timeout_s);
  while (!connected()) {
    if (!ros::ok()) throw std::runtime_error("sim_node: shut down while waiting for the policy");
    if (ros::WallTime::now() >= deadline)
      throw std::runtime_error(
          "sim_node: no policy connected within " + std::to_string(params_.connect_timeout_s) +
          " s (subscribers of " + image_.getTopic() + ": " +
          std::to_string(image_.getNumSubscribers()) + ", of " + joint_states_.getTopic() + ": " +
          std::to_string(joint_states_.getNumSubscribers()) + ", of " + instruction_.getTopic() +
          ": " + std::to_string(instruction_.getNumSubscribers()) + "; publishers of " +
          action_.getTopic() + ": " + std::to_string(action_.getNumPublishers()) + ")");
    ros::WallDuration(0.01).sleep();
  }
}

std::vector<float> SimNode::awaitAction(const ros::Time& stamp, int step) {
  const uint64_t key = stamp.toNSec();
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::duration<double>(params_.action_timeout_s);
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    const auto found = actions_.find(key);
    if (found != actions_.end()) {
      std::vector<float> action = found->second;
      actions_.erase(actions_.begin(), std::next(found));  // older stamps can no longer be used
      return action;
    }
    if (!ros::ok())
      throw std::runtime_error("sim_node: shut down while waiting for the action of step " +
                               std::to_string(step));
    if (std::chrono::steady_clock::now() >= deadline)
      throw std::runtime_error("sim_node: no action stamped " + std::to_string(stamp.toSec()) +
                               " (step " + std::to_string(step) + ") on " + action_.getTopic() +
                               " within " + std::to_string(params_.action_timeout_s) + " s");
    // Short waits, so a shutdown is noticed without a notification.
    action_arrived_.wait_for(lock, std::chrono::milliseconds(100));
  }
}

EpisodeResult SimNode::run() {
  const auto wall_start = std::chrono::steady_clock::now();
  const SceneSpec spec = makeScene(params_.task, params_.seed);
  SimEnv env(spec, params_.render);
  EpisodeRun episode(env, params_.max_steps);
  std::unique_ptr<StepTrace> trace;
  if (!params_.trace_csv.empty()) {
    trace = std::make_unique<StepTrace>(params_.trace_csv);
    trace->beginEpisode(env, params_.policy_name);
  }
  const auto publishClock = [this](const ros::Time& t) {
    rosgraph_msgs::Clock clock;
    clock.clock = t;
    clock_.publish(clock);
  };
  publishClock(ros::Time(params_.start_time_s));
  instruction_.publish(textMessage(spec.instruction));
  task_.publish(textMessage(spec.task));
  scene_spec_.publish(textMessage(spec.toJson()));
  if (params_.lockstep) waitForPolicy();
  episode_.publish(textMessage(bag_layout::episodeStartMarker(0)));

  const CameraIntrinsics camera = env.cameraIntrinsics();
  ros::WallRate pace(params_.real_time_factor / kControlPeriod);
  ros::Time t;
  while (!episode.done()) {
    const int k = episode.steps();
    t = ros::Time(params_.start_time_s + k * kControlPeriod);
    publishClock(t);
    const Observation obs = episode.observe();
    image_.publish(ftncfm_ros::toRos(obs.image, t, kCameraFrame));
    camera_info_.publish(cameraInfoMessage(camera, t));
    joint_states_.publish(
        jointStateMessage(env.jointNames(), env.jointPositions(), env.jointVelocities(), t));
    ee_pose_.publish(endEffectorMessage(env.endEffectorPose(), t));
    const auto poses = env.objectPoses();
    tf_.publish(objectTransformsMessage({poses.begin(), poses.end()}, t));

    std::vector<float> action;
    if (params_.lockstep) {
      action = awaitAction(t, k);
    } else {
      pace.sleep();
      if (!ros::ok()) throw std::runtime_error("sim_node: shut down at step " + std::to_string(k));
      std::lock_guard<std::mutex> lock(mutex_);
      action = latest_action_.empty() ? std::vector<float>(kActionSize, 0.0f) : latest_action_;
    }
    if (trace) trace->record(k, obs, action);
    episode.apply(action);  // SimEnv::step throws naming a wrong size or a non-finite value
  }
  publishClock(ros::Time(params_.start_time_s + episode.steps() * kControlPeriod));
  if (trace) trace->endEpisode();

  EpisodeResult result;
  result.policy = params_.policy_name;
  result.task = spec.task;
  result.seed = spec.seed;
  result.success = episode.success();
  result.steps = episode.steps();
  result.wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (!params_.results_jsonl.empty()) {
    std::ofstream out(params_.results_jsonl, std::ios::app);
    out << result.toJsonLine() << "\n";
    if (!out) throw std::runtime_error("sim_node: cannot append to '" + params_.results_jsonl + "'");
  }
  episode_.publish(textMessage(bag_layout::episodeEndMarker(0, result.success)));
  result_.publish(textMessage(result.toJsonLine()));
  return result;
}

}  // namespace sim
}  // namespace ftncfm
