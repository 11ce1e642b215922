// Every setting of bag ingest, with the defaults of the project's own recorder (docs/ingest.md).
// ROS-free: nodes fill it with loadFromROS (ingest_params_ros.cpp), tools with set().
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ftncfm_core/bag_layout.h"

namespace ros {
class NodeHandle;
}

namespace ftncfm::ingest {

enum class StateSync { kNearest, kLinear };  // how states are sampled at a step time
enum class ActionSource { kTopic, kDeriveFromState, kAuto };  // auto: topic if the bag has it
enum class Segmentation { kPerBag, kMarkers, kTimeGap };      // what one episode is
enum class TaskSource { kAuto, kTopic, kMapping, kInstruction, kFixed };
enum class OnBadEpisode { kFail, kSkip };

struct IngestParams {
  std::vector<std::string> bag_paths;  // any number; processed in this order

  // Topics. An empty topic name means "not recorded".
  std::string image_topic = bag_layout::kImageTopic;                       // sensor_msgs/Image
  std::string compressed_image_topic = bag_layout::kCompressedImageTopic;  // used when no raw image
  std::vector<std::string> joint_state_topics = {
      bag_layout::kJointStatesTopic};  // merged by joint name
  std::string action_topic =
      bag_layout::kActionTopic;  // sensor_msgs/Joy, std_msgs/Float{32,64}MultiArray
  std::string instruction_topic = bag_layout::kInstructionTopic;  // std_msgs/String
  std::string task_topic = bag_layout::kTaskTopic;                // std_msgs/String
  std::string scene_spec_topic = bag_layout::kSceneSpecTopic;     // std_msgs/String (JSON)
  std::string episode_topic =
      bag_layout::kEpisodeTopic;  // std_msgs/String "start k" / "end k success"
  // tf2_msgs/TFMessage: the poses of the world frame's children (the objects) at each sample's
  // step go into Sample::scene_state; a bag without it gives empty scene states.
  std::string tf_topic = bag_layout::kTfTopic;
  std::string world_frame = "world";

  // State: joints selected by name across all JointState topics; empty = every joint of the
  // first episode, ordered by topic (as listed here), then by place in the message.
  std::vector<std::string> joint_names;
  // State from any other message type (a controller state, a pose, odometry): the numbers at the
  // dotted paths state_fields of state_topic, decoded by the definition the bag stores, named by
  // path ("actual.positions[0]", "pose.position.x"). Set, it replaces joint_state_topics.
  std::string state_topic;
  std::vector<std::string> state_fields;

  // Synchronization: one sample per step of a grid at action_rate_hz.
  double action_rate_hz = 10.0;
  StateSync state_sync = StateSync::kLinear;
  double sync_tolerance_s = 0.05;  // a stream counts at a step if it has data this close

  // Action.
  ActionSource action_source = ActionSource::kTopic;
  std::vector<std::string> action_names;  // names of the action topic's entries; empty = a0, a1..
  // Dotted paths of the action topic's numbers (any type, e.g. twist.linear, twist.angular.z);
  // empty = axes of a sensor_msgs/Joy, data of a std_msgs/Float{32,64}MultiArray.
  std::vector<std::string> action_fields;
  // Joints whose velocity (s_{t+1} - s_t) * rate is the derived action; empty = all state joints.
  std::vector<std::string> derived_action_joints;

  // Image output size (the model's input); 0 x 0 keeps the recorded size.
  int image_width = 64;
  int image_height = 64;

  // Episodes.
  Segmentation segmentation = Segmentation::kPerBag;
  double episode_gap_s = 1.0;        // kTimeGap: a silence longer than this starts a new episode
  bool drop_failed_episodes = true;  // kMarkers: leave out episodes whose end marker says failure

  // Task of an episode.
  TaskSource task_source = TaskSource::kAuto;
  std::string task_mapping_file;  // JSON object {"instruction text": "task id", ...}
  std::string fixed_task;         // kFixed: every episode gets this task
  // Instruction of the episodes of a bag that records none: its entry in this JSON object
  // {"bag basename": "instruction"}, else `instruction`.
  std::string instruction_mapping_file;
  std::string instruction;

  // Validation split: this fraction of each task's episodes (whole episodes), chosen by seed.
  double validation_fraction = 0.1;
  uint64_t seed = 0;

  OnBadEpisode on_bad_episode = OnBadEpisode::kFail;

  // Sets one parameter from text (lists as several values); throws std::invalid_argument
  // naming the parameter on an unknown name or a bad value. Names are those of config/ingest.yaml.
  void set(const std::string& name, const std::vector<std::string>& values);
  static const std::vector<std::string>& names();
  // Throws std::invalid_argument naming the first inconsistent parameter.
  void validate() const;
  // Node side (ftncfm_ingest_ros library): reads every name() present under nh.
  void loadFromROS(const ros::NodeHandle& nh);
};

}  // namespace ftncfm::ingest
