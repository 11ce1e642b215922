// The sample schema every stage shares: d = (V, L, S, A) with a stable id (docs/algorithm.md,
// Data).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ftncfm {

// Stable identity of a sample from ingest to coreset.
struct SampleId {
  std::string bag;       // bag file basename; "synthetic" for coreset samples
  uint32_t episode = 0;  // episode index within the bag
  uint32_t step = 0;     // action step within the episode

  std::string str() const;                         // "bag/episode/step"
  static SampleId parse(const std::string& text);  // inverse of str(); throws on bad input
  bool operator==(const SampleId& o) const {
    return bag == o.bag && episode == o.episode && step == o.step;
  }
  bool operator<(const SampleId& o) const;
};

// An 8-bit RGB image, rows top to bottom, pixels interleaved (the layout of sensor_msgs/Image
// rgb8).
struct Image {
  int width = 0;
  int height = 0;
  std::vector<uint8_t> rgb;  // size width * height * 3

  bool empty() const { return rgb.empty(); }
  uint8_t* pixel(int x, int y) { return &rgb[(static_cast<size_t>(y) * width + x) * 3]; }
  const uint8_t* pixel(int x, int y) const {
    return &rgb[(static_cast<size_t>(y) * width + x) * 3];
  }
};

// What a policy sees at one step.
struct Observation {
  Image image;               // camera image V
  std::string instruction;   // language instruction L
  std::vector<float> state;  // proprioceptive state S (joint positions, gripper)
};

// A rigid body's pose in the world frame, as recorded on /tf.
struct ObjectPose {
  std::string name;                          // the /tf child frame (the object's name)
  std::array<double, 3> pos{{0, 0, 0}};      // metres
  std::array<double, 4> quat{{1, 0, 0, 0}};  // w, x, y, z
};

// The scene as it was at a sample's step, so a simulator can rebuild that step from the data set
// alone (stage 2): every object's pose looked up in the recorded /tf at the sample's stamp, and
// the robot's joint positions in double precision (Observation::state holds them as float).
// Empty for samples whose bag has no /tf.
struct SceneState {
  std::vector<ObjectPose> objects;
  std::vector<double> joint_positions;  // in Dataset::state_names order
  bool empty() const { return objects.empty() && joint_positions.empty(); }
};

// One demonstration step.
struct Sample {
  SampleId id;
  std::string task;  // task class (instruction template)
  Observation obs;
  std::vector<float> action;  // commanded action A at this step
  bool rebuildable = false;   // the episode's scene spec is known, so the simulator can rebuild it
  SceneState scene_state;     // object poses and joints at this step (empty if not recorded)
};

}  // namespace ftncfm
