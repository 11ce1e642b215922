// Generates the MJCF of a scene from its SceneSpec: table, gantry gripper, front camera, objects.
#pragma once

#include <string>

#include "ftncfm_sim/scene_spec.h"

namespace ftncfm {
namespace sim {

// Fixed geometry of the manipulator and workspace (metres), shared by the builder, the
// environment's action handling and the layouts.
struct Workspace {
  static constexpr double kTableHalfX = 0.40;
  static constexpr double kTableHalfY = 0.32;
  static constexpr double kObjectHalfX = 0.22;   // objects are placed within |x| <= this
  static constexpr double kObjectHalfY = 0.16;   // and |y| <= this
  static constexpr double kGripperHalfX = 0.30;  // fingertip target limits
  static constexpr double kGripperHalfY = 0.24;
  static constexpr double kGripperMinZ = 0.005;
  static constexpr double kGripperMaxZ = 0.30;
  static constexpr double kFingerTravel = 0.045;  // each finger's slide range (0 open .. closed)
  static constexpr double kCameraFovy = 40.0;     // degrees
};

// Name of the fixed camera and of the fingertip-centre site.
constexpr const char* kCameraName = "front";
constexpr const char* kEndEffectorSite = "ee";

// offwidth/offheight size MuJoCo's offscreen buffer (must be >= the render resolution).
std::string buildMjcf(const SceneSpec& spec, int offwidth = 128, int offheight = 128);

}  // namespace sim
}  // namespace ftncfm
