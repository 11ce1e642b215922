// The benchmark's object pool and color palette: every task draws its scene from the same pool, so
// only the instruction says which object and goal apply. Sizes are chosen to stay visible at 64x64.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "ftncfm_sim/scene_spec.h"

namespace ftncfm {
namespace sim {

// Saturated, mutually distinct colors (names as used in instructions).
std::array<double, 4> colorRgba(const std::string& color_name);  // throws on an unknown name
const std::vector<std::string>& colorNames();

// The pool: red_cube, purple_cube, green_cylinder, yellow_ball, blue_plate, white_bowl, orange_pad.
// Poses are left at the origin; layouts place them.
const std::vector<ObjectSpec>& objectPool();
ObjectSpec poolObject(const std::string& name);  // throws on an unknown name

// A default-sized object of a shape (used by substitution): size per shape as in the pool.
std::vector<double> defaultSize(const std::string& shape);

// Noun used in instructions for a shape ("ball" for sphere).
std::string shapeNoun(const std::string& shape);

}  // namespace sim
}  // namespace ftncfm
