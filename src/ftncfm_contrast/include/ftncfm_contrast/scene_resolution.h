// The simulator side of scene_match.h: which object of a sim::SceneSpec a parsed phrase names.
#pragma once

#include <string>
#include <vector>

#include "ftncfm_contrast/expected.h"
#include "ftncfm_contrast/instruction_parse.h"
#include "ftncfm_contrast/lexicon.h"
#include "ftncfm_contrast/scene_match.h"
#include "ftncfm_sim/scene_spec.h"

namespace ftncfm {
namespace contrast {

// The spec's objects as match descriptors (name, shape, color), in spec order.
std::vector<SceneObject> sceneObjects(const sim::SceneSpec& spec);

// The one object the phrase names, or why none or several (matchSceneObject).
Expected<sim::ObjectSpec, std::string> resolveSceneObject(const ObjectPhrase& phrase,
                                                          const sim::SceneSpec& spec,
                                                          const Lexicon& lexicon);

}  // namespace contrast
}  // namespace ftncfm
