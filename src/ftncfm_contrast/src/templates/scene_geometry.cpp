#include "templates/scene_geometry.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "ftncfm_sim/mjcf_builder.h"
#include "ftncfm_sim/seeded_random.h"

namespace ftncfm {
namespace contrast {

namespace {

// The gripper around its fingertip centre (mjcf_builder.cpp): palm 0.068 x 0.022 half extents,
// fingers from the fingertip centre up, palm top 0.094 above it.
constexpr double kGripperRadius = 0.072;
constexpr double kGripperHeight = 0.094;
// Stacked objects touch along z within this (rest poses are rounded through float recordings).
constexpr double kStackTolerance = 0.002;

}  // namespace

Occupied occupiedBy(const sim::ObjectSpec& o) {
  return {o.name,
          o.pos[0],
          o.pos[1],
          o.footprintRadius(),
          o.pos[2] - o.restHeight(),
          o.pos[2] + o.topOffset()};
}

std::vector<Occupied> occupiedSpace(const sim::SceneSpec& scene,
                                    const std::vector<double>& joint_positions,
                                    const std::string& except) {
  if (!joint_positions.empty() && joint_positions.size() < 3)
    throw std::invalid_argument(
        "occupiedSpace: expected the manipulator joint positions (ee_x, "
        "ee_y, ee_z, ...), got " +
        std::to_string(joint_positions.size()) + " values");
  std::vector<Occupied> occupied;
  for (const auto& o : scene.objects)
    if (o.name != except) occupied.push_back(occupiedBy(o));
  if (joint_positions.empty()) return occupied;
  const double x = joint_positions[0], y = joint_positions[1], z = joint_positions[2];
  occupied.push_back({"gripper", x, y, kGripperRadius, z, z + kGripperHeight});
  return occupied;
}

const Occupied* firstOverlap(const Occupied& object, const std::vector<Occupied>& occupied,
                             double clearance) {
  for (const auto& o : occupied) {
    const bool plan =
        std::hypot(o.x - object.x, o.y - object.y) < o.radius + object.radius + clearance;
    const bool height =
        object.bottom < o.top - kStackTolerance && o.bottom < object.top - kStackTolerance;
    if (plan && height) return &o;
  }
  return nullptr;
}

bool inPlacementArea(const sim::ObjectSpec& object, double x, double y) {
  const double r = object.footprintRadius();
  return std::abs(x) + r <= sim::Workspace::kObjectHalfX &&
         std::abs(y) + r <= sim::Workspace::kObjectHalfY;
}

std::optional<std::array<double, 2>> findFreePlace(
    const sim::ObjectSpec& object, const std::vector<Occupied>& occupied, double clearance,
    const std::function<bool(double, double)>& accept, int tries, uint64_t seed) {
  sim::SeededRandom rng(seed, "free_place");
  using W = sim::Workspace;
  for (int t = 0; t < tries; ++t) {
    const double x = rng.uniform(-W::kObjectHalfX, W::kObjectHalfX);
    const double y = rng.uniform(-W::kObjectHalfY, W::kObjectHalfY);
    if (!inPlacementArea(object, x, y)) continue;
    sim::ObjectSpec placed = object;
    placed.pos = {{x, y, object.restHeight()}};
    if (firstOverlap(occupiedBy(placed), occupied, clearance)) continue;
    if (accept(x, y)) return std::array<double, 2>{{x, y}};
  }
  return std::nullopt;
}

std::string formatPlace(double x, double y) {
  char text[64];
  std::snprintf(text, sizeof(text), "(%.3f, %.3f)", x, y);
  return text;
}

}  // namespace contrast
}  // namespace ftncfm
