// Compiles MJCF text into an mjModel (through an in-memory VFS), with errors as exceptions.
#pragma once

#include <string>

#include <mujoco/mujoco.h>

namespace ftncfm {
namespace sim {

// Throws std::invalid_argument with MuJoCo's message, prefixed by `origin` (a file name or
// "scene <task>/<seed>"). The caller owns the model (mj_deleteModel).
mjModel* compileMjcf(const std::string& xml, const std::string& origin);
mjModel* loadMjcfFile(const std::string& path);

}  // namespace sim
}  // namespace ftncfm
