// The scene spec: everything needed to rebuild one episode's scene (objects with identity, shape,
// color, size and initial pose; the task's instruction and its key/reference object and relation).
// It travels as JSON (the /scene_spec topic) and is the unit counterexample templates edit.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace ftncfm {
namespace sim {

// Bumped whenever the MJCF generated from the same spec changes (geometry, camera, physics).
constexpr int kGeneratorVersion = 1;

// Shapes and the meaning of ObjectSpec::size for each (metres):
//   "cube"     [half_side]
//   "cylinder" [radius, half_height]
//   "sphere"   [radius]
//   "bowl"     [inner_half_side, wall_height]   (open box tray built from 5 box geoms)
//   "plate"    [radius, half_thickness]          (flat disc)
//   "pad"      [half_side, half_thickness]       (flat square)
struct ObjectSpec {
  std::string name;   // unique in the scene, e.g. "red_cube"
  std::string shape;  // see above
  std::string color;  // color name used in instructions, e.g. "red"
  std::array<double, 4> rgba{{1, 1, 1, 1}};
  std::vector<double> size;                  // shape-dependent, see above
  std::array<double, 3> pos{{0, 0, 0}};      // initial body position (world), z of the body centre
  std::array<double, 4> quat{{1, 0, 0, 0}};  // initial orientation (w, x, y, z)

  // Radius of the object's footprint on the table (for layout and relations).
  double footprintRadius() const;
  // Height of the body centre above the table when resting upright.
  double restHeight() const;
  // Height of the object's top above its body centre.
  double topOffset() const;
  // Whether the gripper can grasp and carry it.
  bool graspable() const;
};

struct SceneSpec {
  int generator_version = kGeneratorVersion;
  std::string task;  // task id, e.g. "pick_ball_into_bowl"
  uint64_t seed = 0;
  std::string instruction;       // the phrasing chosen for this episode
  std::string key_object;        // object the instruction is about
  std::string reference_object;  // object the relation refers to ("" if none)
  std::string relation;  // "touch", "left_of", "right_of", "in_front_of", "behind", "in", "on"
  std::array<double, 3> gripper_start{{0, 0, 0.2}};  // initial fingertip centre (world)
  std::vector<ObjectSpec> objects;

  const ObjectSpec& object(const std::string& name) const;  // throws if absent
  ObjectSpec& object(const std::string& name);
  bool hasObject(const std::string& name) const;

  // Canonical JSON (keys sorted); includes "hash".
  std::string toJson() const;
  // Throws std::invalid_argument naming the missing/bad field; a present "hash" must match.
  static SceneSpec fromJson(const std::string& text);
  // FNV-1a 64 of the canonical JSON without the hash field, as 16 hex digits. Stable across runs.
  std::string hash() const;
  // Throws std::invalid_argument if names repeat, shapes are unknown, sizes do not fit the shape,
  // or key/reference objects are missing.
  void validate() const;
};

// Reads a spec from a JSON file; errors name the file.
SceneSpec loadSceneSpecFile(const std::string& path);

}  // namespace sim
}  // namespace ftncfm
