// Edits of a scene spec by object name: the building blocks of counterexample templates
// (substitution, size scaling, position change). Each returns a new, validated spec with a new
// hash; apply it with SimEnv::rebuild. Start from SimEnv::currentSpec() to edit the scene as it is
// at a recorded step rather than at its initial state.
#pragma once

#include <string>

#include "ftncfm_sim/scene_spec.h"

namespace ftncfm {
namespace sim {

// Multiplies every size of the object by factor (> 0); a resting object stays on its support.
SceneSpec scaleObject(const SceneSpec& spec, const std::string& name, double factor);
// New color name (see object_catalog.h); the object keeps its name (its identity).
SceneSpec recolorObject(const SceneSpec& spec, const std::string& name, const std::string& color);
// Moves the object to (x, y) on the table, resting upright (orientation kept).
SceneSpec moveObject(const SceneSpec& spec, const std::string& name, double x, double y);
// Puts an object of another shape (default size of that shape, same color unless given) in the
// object's place. It is named "<color>_<noun>" (e.g. "red_ball"); key_object / reference_object
// follow it, so the instruction's object slot now holds the substitute.
SceneSpec substituteObject(const SceneSpec& spec, const std::string& name, const std::string& shape,
                           const std::string& color = "");

}  // namespace sim
}  // namespace ftncfm
