#include "ftncfm_sim/success.h"

#include <cmath>
#include <stdexcept>

namespace ftncfm {
namespace sim {

namespace {

constexpr double kLateralTolerance = 0.06;  // |offset| across the relation's axis
constexpr double kSideGap = 0.02;           // clearance beyond the reference's footprint
constexpr double kMaxSideDistance = 0.25;   // "left of" still means near it
constexpr double kRestTolerance = 0.015;    // how far above its resting height an object may be

bool onTable(const ObjectSpec& o, const Pose& p) {
  return p.pos[2] < o.restHeight() + kRestTolerance;
}

// Side relations along a unit axis (sx, sy) pointing from the reference to the goal side.
bool sideOf(double sx, double sy, const ObjectSpec& key, const Pose& kp, const ObjectSpec& ref,
            const Pose& rp) {
  const double dx = kp.pos[0] - rp.pos[0], dy = kp.pos[1] - rp.pos[1];
  const double along = dx * sx + dy * sy;
  const double across = -dx * sy + dy * sx;
  return along > ref.footprintRadius() + kSideGap && along < kMaxSideDistance &&
         std::abs(across) < kLateralTolerance && onTable(key, kp);
}

}  // namespace

bool relationHolds(const std::string& relation, const ObjectSpec& key, const Pose& kp,
                   const ObjectSpec& ref, const Pose& rp) {
  // Image-frame relations: the camera looks along +y, so left is -x and "in front of" is -y.
  if (relation == "left_of") return sideOf(-1, 0, key, kp, ref, rp);
  if (relation == "right_of") return sideOf(1, 0, key, kp, ref, rp);
  if (relation == "in_front_of") return sideOf(0, -1, key, kp, ref, rp);
  if (relation == "behind") return sideOf(0, 1, key, kp, ref, rp);
  const double dx = kp.pos[0] - rp.pos[0], dy = kp.pos[1] - rp.pos[1];
  const double dz = kp.pos[2] - rp.pos[2];
  if (relation == "in") {
    if (ref.shape != "bowl") return false;
    // Offsets in the tray's own frame (it may have been turned).
    const auto& q = rp.quat;
    const double yaw =
        std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
    const double lx = std::cos(yaw) * dx + std::sin(yaw) * dy;
    const double ly = -std::sin(yaw) * dx + std::cos(yaw) * dy;
    const double inner = ref.size[0];
    return std::abs(lx) < inner && std::abs(ly) < inner && dz < ref.size[1] + 0.01 && dz > 0;
  }
  if (relation == "on") {
    const double radius = ref.size[0];
    const double top = ref.topOffset();
    const double rest = top + key.restHeight();
    return std::hypot(dx, dy) < radius && dz > rest - 0.01 && dz < rest + kRestTolerance;
  }
  throw std::invalid_argument("unknown relation '" + relation + "'");
}

bool taskSucceeded(const SimEnv& env) {
  const SceneSpec& spec = env.spec();
  if (spec.relation == "touch") return env.gripperTouches(spec.key_object);
  const ObjectSpec& key = spec.object(spec.key_object);
  const ObjectSpec& ref = spec.object(spec.reference_object);
  if (!relationHolds(spec.relation, key, env.objectPose(key.name), ref, env.objectPose(ref.name)))
    return false;
  // Placed objects must be let go; pushed ones are on the table already (relationHolds).
  if (spec.relation == "in" || spec.relation == "on") return !env.gripperTouches(key.name);
  return true;
}

}  // namespace sim
}  // namespace ftncfm
