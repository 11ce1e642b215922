// Writes small recordings in the layout of the project's recorder (docs/ingest.md), with knobs
// for every bad-input case: the shared source of bags for the ingest tests and ingest_bench.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ftncfm_core/bag_layout.h"
#include "ftncfm_core/sample.h"

namespace ftncfm::ingest {

struct SyntheticEpisode {
  uint32_t index = 0;    // k of the episode markers
  uint32_t steps = 4;    // control steps
  double start_s = 1.0;  // stamp (and receive time) of step 0
  double rate_hz = 10.0;
  int width = 8, height = 6;
  std::string encoding = "rgb8";  // sensor_msgs/Image encoding (rgb8, bgr8, mono8, ...)
  // Non-empty: publish sensor_msgs/CompressedImage with this format instead; the codec is the
  // word before "compressed" ("rgb8; jpeg compressed bgr8"), the file's channel order after it.
  std::string compressed_format;
  // JointState publishers: topic -> joint names it carries.
  std::vector<std::pair<std::string, std::vector<std::string>>> joint_topics = {
      {bag_layout::kJointStatesTopic, {"j0", "j1"}}};
  bool action = true;  // sensor_msgs/Joy on /action, axes = syntheticAction()
  // Non-empty: the state goes out as control_msgs/JointTrajectoryControllerState (a type not
  // installed here; hand-serialized with its definition) on this topic instead of JointState:
  // the first joint topic's names, actual.positions = syntheticJoint, desired = actual + 1.
  std::string controller_state_topic;
  // The action as geometry_msgs/TwistStamped: linear = syntheticAction()[0..2], angular.z = [3].
  bool twist_action = false;
  std::string instruction = "push the red cube left of the bowl";  // "" = none
  std::string task;                                                // "" = no /task message
  std::string scene_spec;                                          // "" = no /scene_spec message
  // Objects whose poses (syntheticObjectPose) go on /tf, children of "world", at every tf_every-th
  // step from tf_first_step on; empty = no /tf topic. tf_nested_child, if set, is a child of the
  // first object (not an object itself).
  std::vector<std::string> tf_objects;
  uint32_t tf_every = 1;
  uint32_t tf_first_step = 0;
  std::string tf_nested_child;
  bool markers = false;  // "start k" / "end k success|failure" on /episode
  bool success = true;
  bool end_marker = true;
  // Faults (-1 = none): the step at which they happen.
  int nan_state_step = -1;
  int inf_action_step = -1;
  int backwards_stamp_step = -1;   // the JointState header stamp jumps 0.5 s back
  int short_image_step = -1;       // image data one byte short
  int unknown_encoding_step = -1;  // encoding "yuv422"
  int corrupt_length_step = -1;    // the JointState's name count field says 2^30 (bytes unchanged)
};

// The deterministic content: tests compare ingest output against these.
double syntheticJoint(size_t joint, uint32_t step);  // joint index across all topics, in order
std::vector<float> syntheticAction(uint32_t step);   // 4 axes
void syntheticColor(uint32_t step, uint8_t rgb[3]);  // the uniform color of step's image
// Object `object` of tf_objects (named name) at step: moving linearly and turning about z at a
// constant rate, so tf2's interpolation (linear, slerp) between stamps gives it exactly.
ObjectPose syntheticObjectPose(const std::string& name, size_t object, uint32_t step);

// control_msgs/JointTrajectoryControllerState as an arm controller records it (Debian has no
// control_msgs): its type, MD5 and full definition text, and its serialization.
struct ControllerState {
  double stamp_s = 0.0;
  std::vector<std::string> joint_names;
  std::vector<double> desired, actual;  // positions; error = desired - actual
};
extern const char* const kControllerStateType;
const std::string& controllerStateDefinition();
std::vector<uint8_t> serializeControllerState(const ControllerState& state);

class SyntheticBagWriter {
 public:
  // compression: "none", "bz2" or "lz4".
  explicit SyntheticBagWriter(const std::string& path, const std::string& compression = "none");
  ~SyntheticBagWriter();
  void write(const SyntheticEpisode& episode);
  // A std_msgs/String on any topic at time t (e.g. a marker or instruction out of order).
  void writeString(const std::string& topic, double t, const std::string& text);
  // A message of any type as bytes with its definition, as a recorder of that type would.
  void writeRaw(const std::string& topic, double t, const std::string& datatype,
                const std::string& md5, const std::string& definition,
                const std::vector<uint8_t>& bytes);
  uint64_t bytes() const;  // bytes written so far (approximate until close)
  void close();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// `count` bags in `folder` (created), bag k holding one episode shaped like `episode` with index k,
// named episode0000.bag, episode0001.bag, ... (name order = index order); their paths in order.
std::vector<std::string> writeOneEpisodeBags(const std::string& folder, uint32_t count,
                                             SyntheticEpisode episode);

}  // namespace ftncfm::ingest
