// sim_node: the benchmark as a robot on ROS. It builds the scene of one task and evaluation seed
// (makeScene), publishes the benchmark's topics (the recorder's layout, core/bag_layout.h) and
// executes the actions it receives, one episode per run (EpisodeRun, shared with the library
// evaluator, so the same actions give the same episode).
//
// Lockstep (default, for evaluation): the node owns /clock (use_sim_time). Step k: /clock = t_k,
// then the observation stamped t_k (image, camera info, joint states, end-effector pose, /tf);
// then it waits for the /action whose header stamp is t_k, applies it (SimEnv::step) and goes to
// t_{k+1} = t_k + the control period. The policy can take as long as it needs; an episode over
// ROS is step for step the episode the evaluator runs in process. Before step 0 it waits until
// the policy is connected (subscribed to image and joint states, publishing actions).
// Free-running (lockstep: false, as on a robot): it steps every control period of wall time
// (scaled by real_time_factor) with the newest action received (zeros before the first).
// The episode ends on success or at the cap; then "end 0 success|failure" on /episode and the
// result (EpisodeResult's JSON line) latched on ~result, optionally a trace CSV (step_trace.h)
// and a results JSONL line, the formats of ftncfm_evaluate.
#pragma once

#include <ros/ros.h>
#include <sensor_msgs/Joy.h>

#include <condition_variable>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "ftncfm_sim/evaluation.h"
#include "ftncfm_sim/renderer.h"

namespace ftncfm {
namespace sim {

struct SimNodeParams {
  std::string task = "reach_red_cube";
  uint64_t seed = kEvaluationSeedBase;  // evaluation seeds start at kEvaluationSeedBase
  int max_steps = 0;                    // > 0 lowers the task's episode cap
  RenderOptions render;
  bool lockstep = true;
  double start_time_s = 1.0;        // sim time of step 0 (a zero /clock means "no time yet")
  double action_timeout_s = 60.0;   // lockstep: wall seconds to wait for one step's action
  double connect_timeout_s = 60.0;  // lockstep: wall seconds to wait for the policy to connect
  double real_time_factor = 1.0;    // free-running: sim seconds per wall second
  std::string policy_name = "ros_policy";  // the label in the trace and the result
  std::string trace_csv;                   // "" = none
  std::string results_jsonl;               // "" = none; else the result line is appended
  bool exit_when_done = true;  // false: keep the node (and its latched topics) up after the episode
  // Throws std::invalid_argument naming the parameter on a bad value.
  static SimNodeParams loadFromROS(const ros::NodeHandle& private_nh);
};

class SimNode {
 public:
  // Topics under nh (the benchmark's absolute names by default), ~result under private_nh.
  // Actions arrive on a spinner thread: run the node with an AsyncSpinner.
  SimNode(ros::NodeHandle& nh, ros::NodeHandle& private_nh, const SimNodeParams& params);

  // Runs the episode (blocking) and publishes its outcome. Throws std::runtime_error on a
  // timeout (naming the step and what was missing), ROS shutdown or a bad action.
  EpisodeResult run();

 private:
  void onAction(const sensor_msgs::Joy::ConstPtr& msg);
  void waitForPolicy();
  std::vector<float> awaitAction(const ros::Time& stamp, int step);

  SimNodeParams params_;
  ros::Publisher clock_, image_, camera_info_, joint_states_, ee_pose_, tf_, instruction_, task_,
      scene_spec_, episode_, result_;
  ros::Subscriber action_;
  std::mutex mutex_;
  std::condition_variable action_arrived_;
  std::map<uint64_t, std::vector<float>> actions_;  // by stamp (ns), lockstep
  std::vector<float> latest_action_;                // free-running
};

}  // namespace sim
}  // namespace ftncfm
