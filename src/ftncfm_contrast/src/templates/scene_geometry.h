// Table geometry the templates share: what occupies space (objects and the gripper, as upright
// cylinders around their footprints) and a seeded search for a free, reachable place.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "ftncfm_sim/scene_spec.h"

namespace ftncfm {
namespace contrast {

// An upright cylinder: footprint centre and radius, bottom and top heights (world z).
struct Occupied {
  std::string what;  // object name or "gripper"
  double x = 0, y = 0, radius = 0, bottom = 0, top = 0;
};

Occupied occupiedBy(const sim::ObjectSpec& object);
// The scene's objects except `except`, and the gripper (fingers and palm) at the joint positions
// unless joint_positions is empty.
std::vector<Occupied> occupiedSpace(const sim::SceneSpec& scene,
                                    const std::vector<double>& joint_positions,
                                    const std::string& except);
// The first of `occupied` that comes within `clearance` of `object` in plan and overlaps it in
// height (objects stacked on each other do not overlap), or nullptr.
const Occupied* firstOverlap(const Occupied& object, const std::vector<Occupied>& occupied,
                             double clearance);

// Whether an object's footprint at (x, y) lies in the area the benchmark places objects in (the
// gripper reaches all of it, the camera sees all of it).
bool inPlacementArea(const sim::ObjectSpec& object, double x, double y);

// A uniformly drawn place (x, y) for `object` resting on the table, in the placement area, clear
// of `occupied` and accepted by `accept`; nullopt after `tries` candidates.
std::optional<std::array<double, 2>> findFreePlace(
    const sim::ObjectSpec& object, const std::vector<Occupied>& occupied, double clearance,
    const std::function<bool(double x, double y)>& accept, int tries, uint64_t seed);

std::string formatPlace(double x, double y);  // "(0.104, -0.020)"

}  // namespace contrast
}  // namespace ftncfm
