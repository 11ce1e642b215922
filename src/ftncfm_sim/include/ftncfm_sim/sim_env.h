// The simulated tabletop environment: one scene (from a SceneSpec), a gantry gripper driven at
// 10 Hz by [vx, vy, vz, gripper], a fixed camera, privileged state for experts and rebuilding.
#pragma once

#include <array>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "ftncfm_sim/renderer.h"
#include "ftncfm_sim/scene_spec.h"
#include "ftncfm_core/sample.h"

namespace ftncfm {
namespace sim {

// Action space (fixed): [vx, vy, vz, gripper]. Velocities of the fingertip centre in m/s (world
// frame), each clipped to +-kMaxSpeed; gripper in [-1 open, +1 closed], clipped (values between
// set the finger position proportionally).
constexpr double kControlPeriod = 0.1;  // s (10 Hz)
constexpr double kMaxSpeed = 0.2;       // m/s per axis
constexpr int kActionSize = 4;

struct Pose {
  std::array<double, 3> pos{{0, 0, 0}};
  std::array<double, 4> quat{{1, 0, 0, 0}};  // w, x, y, z
};

class SimEnv {
 public:
  explicit SimEnv(const SceneSpec& spec, const RenderOptions& options = RenderOptions());
  ~SimEnv();
  SimEnv(const SimEnv&) = delete;
  SimEnv& operator=(const SimEnv&) = delete;

  // Back to the spec's initial state (objects at their spec poses, gripper open at gripper_start).
  void reset();
  // Applies the action for one control period (kControlPeriod of simulated time). Throws
  // std::invalid_argument on a wrong size or a non-finite value.
  void step(const std::vector<float>& action);

  Observation observe();  // rendered image (empty when backend "none"), instruction, state
  Image render();         // throws if the backend is "none"

  const SceneSpec& spec() const { return spec_; }
  const RenderOptions& renderOptions() const { return options_; }
  std::string renderBackend() const;  // "egl", "osmesa" or "none"

  // Manipulator joints in state order: ee_x, ee_y, ee_z, finger_left, finger_right (metres).
  const std::vector<std::string>& jointNames() const { return joint_names_; }
  std::vector<double> jointPositions() const;
  std::vector<double> jointVelocities() const;
  std::vector<float> state() const;  // the proprioceptive state S = joint positions (float)

  Pose endEffectorPose() const;  // fingertip centre, world frame
  Pose objectPose(const std::string& name) const;
  std::map<std::string, Pose> objectPoses() const;
  // Sets qpos of the manipulator joints and the named objects (others keep theirs), zeroes
  // velocities, aligns actuator targets with the joints, and calls mj_forward.
  void setState(const std::vector<double>& joint_positions,
                const std::map<std::string, Pose>& object_poses);

  bool success() const;  // the task's predicate on the current state (see success.h)
  int stepCount() const { return steps_; }
  double simTime() const;
  int maxSteps() const;  // episode cap of the spec's task (100 if the task is unknown)

  CameraIntrinsics cameraIntrinsics() const;

  // The spec with every object's pose set to its current pose (the start for scene edits).
  SceneSpec currentSpec() const;
  // Replaces the scene by another spec (an edit, see scene_edit.h, or another seed) and rebuilds
  // model and renderer (the GL context is kept). Objects take the spec's poses; keep_state keeps
  // the manipulator joints, step count and time, otherwise the environment is reset.
  void rebuild(const SceneSpec& spec, bool keep_state = true);

  // Whether any gripper geom touches the named object; whether both fingers do (a grasp).
  bool gripperTouches(const std::string& object) const;
  bool isGrasped(const std::string& object) const;

  const mjModel* model() const { return model_; }
  const mjData* data() const { return data_; }

 private:
  void load(const SceneSpec& spec);
  void freeModel();
  void syncTargetsToJoints();
  bool touches(const std::string& object, bool require_both_fingers) const;

  SceneSpec spec_;
  RenderOptions options_;
  mjModel* model_ = nullptr;
  mjData* data_ = nullptr;
  std::unique_ptr<Renderer> renderer_;
  std::vector<std::string> joint_names_;
  std::vector<int> joint_qpos_, joint_dof_;
  int ee_site_ = -1;
  int z_dof_ = -1;
  double lifted_mass_ = 0;                   // mass the z actuator carries (gravity compensated)
  std::array<double, 3> target_{{0, 0, 0}};  // integrated position targets of x, y, z
  int steps_ = 0;
};

}  // namespace sim
}  // namespace ftncfm
