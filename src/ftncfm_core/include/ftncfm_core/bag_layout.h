// The recorded bag layout every ftncfm bag follows (docs/interfaces.md, "Recorded bags"): the
// topic names and the episode markers. The recorder and the coreset export write it, the test and
// bench writers fake it, and ingest's defaults read it: one definition for all of them.
#pragma once

#include <cstdint>
#include <string>

namespace ftncfm::bag_layout {

constexpr const char* kEpisodeTopic = "/episode";          // std_msgs/String markers, below
constexpr const char* kTaskTopic = "/task";                // std_msgs/String, latched
constexpr const char* kInstructionTopic = "/instruction";  // std_msgs/String, latched
constexpr const char* kSceneSpecTopic = "/scene_spec";     // std_msgs/String (JSON), latched
constexpr const char* kImageTopic = "/camera/image_raw";   // sensor_msgs/Image
constexpr const char* kCompressedImageTopic = "/camera/image_raw/compressed";
constexpr const char* kCameraInfoTopic = "/camera/camera_info";
constexpr const char* kJointStatesTopic = "/joint_states";  // sensor_msgs/JointState
constexpr const char* kEndEffectorPoseTopic = "/ee_pose";   // geometry_msgs/PoseStamped
constexpr const char* kActionTopic = "/action";             // sensor_msgs/Joy
constexpr const char* kTfTopic = "/tf";                     // tf2_msgs/TFMessage

// "start <k>" and "end <k> success|failure" on kEpisodeTopic.
inline std::string episodeStartMarker(uint32_t episode) {
  return "start " + std::to_string(episode);
}
inline std::string episodeEndMarker(uint32_t episode, bool success) {
  return "end " + std::to_string(episode) + (success ? " success" : " failure");
}

}  // namespace ftncfm::bag_layout
