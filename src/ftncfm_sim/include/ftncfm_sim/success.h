// Success predicates. They depend only on the spec's relation, key and reference objects and the
// current poses, so an edited scene (moved, scaled, substituted object) is judged consistently.
#pragma once

#include <map>
#include <string>

#include "ftncfm_sim/scene_spec.h"
#include "ftncfm_sim/sim_env.h"

namespace ftncfm {
namespace sim {

// Geometric part of a relation between the key object (at key_pose) and the reference object:
//   left_of / right_of: key centre beyond the reference's side along x by more than
//     (reference footprint radius + 0.02 m) and within 0.06 m of it along y, both on the table;
//   in_front_of / behind: the same along -y / +y;
//   in (bowl): key centre inside the tray's inner square, below the wall top;
//   on (plate, pad): key centre within the reference's radius, resting on its top surface.
// "touch" has no geometric part (see taskSucceeded). Throws on an unknown relation.
bool relationHolds(const std::string& relation, const ObjectSpec& key, const Pose& key_pose,
                   const ObjectSpec& reference, const Pose& reference_pose);

// The full predicate: touch = a gripper geom contacts the key object; in/on also require that the
// gripper released it (no finger touches it); push relations require it on the table.
bool taskSucceeded(const SimEnv& env);

}  // namespace sim
}  // namespace ftncfm
