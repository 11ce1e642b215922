#include "ftncfm_sim/expert_policy.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "ftncfm_sim/task_registry.h"

namespace ftncfm {
namespace sim {

namespace {

constexpr double kGain = 5.0;           // 1/s: proportional gain on the fingertip error
constexpr double kTravelHeight = 0.14;  // carry / fly height of the fingertips
constexpr double kPushHeight = 0.015;   // fingertip height while pushing
constexpr double kPusherHalf = 0.02;    // half extent of the closed fingers seen by the object
constexpr float kOpen = -1.0f, kClose = 1.0f;

double planarDistance(const std::array<double, 3>& a, double x, double y) {
  return std::hypot(a[0] - x, a[1] - y);
}

}  // namespace

void ExpertPolicy::reset(const std::string& /*instruction*/) { enter("start"); }

const std::vector<std::string>& ExpertPolicy::phases(const std::string& family) {
  static const std::vector<std::string> reach = {"start", "approach", "descend"};
  static const std::vector<std::string> push = {"start",   "rise", "approach",
                                                "descend", "push", "retreat"};
  static const std::vector<std::string> pick_place = {
      "start", "approach", "descend", "close", "lift", "carry", "lower", "release", "retreat"};
  if (family == "reach") return reach;
  if (family == "push") return push;
  if (family == "pick_place") return pick_place;
  throw std::invalid_argument("expert: no strategy for family '" + family + "'");
}

void ExpertPolicy::resumeAt(const std::string& phase, int phase_steps) {
  const auto& known = phases(findTask(env_->spec().task).family);
  if (std::find(known.begin(), known.end(), phase) == known.end()) {
    std::string list;
    for (const auto& p : known) list += (list.empty() ? "" : ", ") + p;
    throw std::invalid_argument("expert: task " + env_->spec().task + " has no phase '" + phase +
                                "' (phases: " + list + ")");
  }
  if (phase_steps < 0) throw std::invalid_argument("expert: phase_steps must be >= 0");
  phase_ = phase;
  phase_steps_ = phase_steps;
}

void ExpertPolicy::enter(const std::string& phase) {
  phase_ = phase;
  phase_steps_ = 0;
}

std::vector<float> ExpertPolicy::towards(double x, double y, double z, float gripper) const {
  const auto p = env_->endEffectorPose().pos;
  const double goal[3] = {x, y, z};
  std::vector<float> a(kActionSize);
  for (int i = 0; i < 3; ++i)
    a[i] = static_cast<float>(std::clamp(kGain * (goal[i] - p[i]), -kMaxSpeed, kMaxSpeed));
  a[3] = gripper;
  return a;
}

std::vector<float> ExpertPolicy::act(const Observation& /*obs*/) {
  const std::string& family = findTask(env_->spec().task).family;
  std::vector<float> a;
  if (family == "reach")
    a = reach();
  else if (family == "push")
    a = push();
  else if (family == "pick_place")
    a = pickPlace();
  else
    throw std::logic_error("expert: no strategy for family '" + family + "'");
  ++phase_steps_;
  return a;
}

std::vector<float> ExpertPolicy::reach() {
  const SceneSpec& spec = env_->spec();
  const ObjectSpec& key = spec.object(spec.key_object);
  const auto k = env_->objectPose(key.name).pos;
  const auto p = env_->endEffectorPose().pos;
  const double top = k[2] + key.topOffset();
  // Above the object first, then straight down onto its top (a little into it, so it touches).
  if (phase_ != "descend" && planarDistance(p, k[0], k[1]) < 0.012) enter("descend");
  if (phase_ == "descend") return towards(k[0], k[1], top - 0.02, kClose);
  if (phase_ != "approach") enter("approach");
  return towards(k[0], k[1], top + 0.05, kClose);
}

std::vector<float> ExpertPolicy::push() {
  const SceneSpec& spec = env_->spec();
  const ObjectSpec& key = spec.object(spec.key_object);
  const ObjectSpec& ref = spec.object(spec.reference_object);
  const auto k = env_->objectPose(key.name).pos;
  const auto r = env_->objectPose(ref.name).pos;
  const auto p = env_->endEffectorPose().pos;
  double ux = 0, uy = 0;
  if (spec.relation == "left_of")
    ux = -1;
  else if (spec.relation == "right_of")
    ux = 1;
  else if (spec.relation == "in_front_of")
    uy = -1;
  else if (spec.relation == "behind")
    uy = 1;
  const double along = ref.footprintRadius() + 0.055;
  const double gx = r[0] + ux * along, gy = r[1] + uy * along;
  double dx = gx - k[0], dy = gy - k[1];
  const double remaining = std::hypot(dx, dy);
  if (remaining > 1e-6) {
    dx /= remaining;
    dy /= remaining;
  }
  // Contact point behind the object, and a staging point a little further back.
  const double contact = key.size[0] + kPusherHalf;
  const double cx = k[0] - dx * contact, cy = k[1] - dy * contact;
  const double sx = k[0] - dx * (contact + 0.03), sy = k[1] - dy * (contact + 0.03);
  if (phase_ == "start") enter("rise");
  if (phase_ == "rise") {
    if (p[2] > kTravelHeight - 0.03)
      enter("approach");
    else
      return towards(p[0], p[1], kTravelHeight, kClose);
  }
  if (phase_ == "approach") {
    if (planarDistance(p, sx, sy) < 0.012)
      enter("descend");
    else
      return towards(sx, sy, kTravelHeight, kClose);
  }
  if (phase_ == "descend") {
    if (p[2] < kPushHeight + 0.01)
      enter("push");
    else
      return towards(sx, sy, kPushHeight, kClose);
  }
  if (phase_ == "push") {
    // Lateral offset of the pusher from the line through the object along the push direction.
    const double ex = p[0] - cx, ey = p[1] - cy;
    const double lateral = -ex * dy + ey * dx;
    const double behind = -(ex * dx + ey * dy);
    if (std::abs(lateral) > 0.03 || behind > 0.08) {
      enter("rise");
      return towards(p[0], p[1], kTravelHeight, kClose);
    }
    if (remaining < 0.01)
      enter("retreat");
    else {
      std::vector<float> a = towards(cx + dx * 0.03, cy + dy * 0.03, kPushHeight, kClose);
      // Slow down near the goal so the object does not slide past it.
      const double cap = std::clamp(remaining * 3.0, 0.04, 0.12);
      const double n = std::hypot(a[0], a[1]);
      if (n > cap) {
        a[0] = static_cast<float>(a[0] * cap / n);
        a[1] = static_cast<float>(a[1] * cap / n);
      }
      return a;
    }
  }
  return towards(p[0], p[1], kTravelHeight, kClose);  // retreat
}

std::vector<float> ExpertPolicy::pickPlace() {
  const SceneSpec& spec = env_->spec();
  const ObjectSpec& key = spec.object(spec.key_object);
  const ObjectSpec& ref = spec.object(spec.reference_object);
  const auto k = env_->objectPose(key.name).pos;
  const auto r = env_->objectPose(ref.name).pos;
  const auto p = env_->endEffectorPose().pos;
  const double grasp_z = std::max(0.01, 0.4 * key.restHeight());
  // Release with the object's bottom 1.5 cm above the reference's top.
  const double release_z = r[2] + ref.topOffset() + 0.015 + grasp_z;
  if (phase_ == "start") enter("approach");
  if (phase_ == "approach") {
    if (planarDistance(p, k[0], k[1]) < 0.008)
      enter("descend");
    else {
      // Rise before flying if low, so open fingers do not sweep other objects.
      const bool low = p[2] < kTravelHeight - 0.04 && planarDistance(p, k[0], k[1]) > 0.02;
      if (low) return towards(p[0], p[1], kTravelHeight, kOpen);
      return towards(k[0], k[1], kTravelHeight, kOpen);
    }
  }
  if (phase_ == "descend") {
    if (p[2] < grasp_z + 0.006)
      enter("close");
    else
      return towards(k[0], k[1], grasp_z, kOpen);
  }
  if (phase_ == "close") {
    if (phase_steps_ >= 4)
      enter("lift");
    else
      return towards(p[0], p[1], grasp_z, kClose);
  }
  if (phase_ == "lift") {
    if (p[2] > kTravelHeight - 0.02) {
      if (k[2] > key.restHeight() + 0.05)
        enter("carry");
      else
        enter("approach");  // the grasp failed: try again
    } else {
      return towards(p[0], p[1], kTravelHeight, kClose);
    }
  }
  if (phase_ == "carry") {
    if (k[2] < key.restHeight() + 0.03)
      enter("approach");  // dropped on the way
    else if (planarDistance(p, r[0], r[1]) < 0.01)
      enter("lower");
    else
      return towards(r[0], r[1], kTravelHeight, kClose);
  }
  if (phase_ == "lower") {
    if (p[2] < release_z + 0.006)
      enter("release");
    else
      return towards(r[0], r[1], release_z, kClose);
  }
  if (phase_ == "release") {
    if (phase_steps_ >= 3)
      enter("retreat");
    else
      return towards(p[0], p[1], p[2], kOpen);
  }
  if (phase_ != "retreat") enter("retreat");
  return towards(p[0], p[1], kTravelHeight, kOpen);
}

}  // namespace sim
}  // namespace ftncfm
