// Matching a parsed object phrase to the objects of a scene, given as plain descriptors so this
// library needs no simulator (the benchmark names objects color_shape: "red_cube", "white_bowl").
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "ftncfm_contrast/expected.h"
#include "ftncfm_contrast/instruction_parse.h"
#include "ftncfm_contrast/lexicon.h"

namespace ftncfm {
namespace contrast {

struct SceneObject {
  std::string name;   // "yellow_ball"
  std::string shape;  // "sphere": mapped through the lexicon's synonyms ("sphere" -> "ball")
  std::string color;  // "yellow"
};

// The scene-style name a phrase spells: color and noun joined by '_' ("red_cube"; "bowl" when
// no color is named, which is why a match goes through matchSceneObject, not the name).
std::string sceneObjectName(const ObjectPhrase& object);

// The index of the one scene object whose shape (or the noun in its name) is the phrase's noun
// and whose color is the phrase's color when one is named; the generic noun "object" matches any
// shape. Error (a reason) when none or several match.
Expected<size_t, std::string> matchSceneObject(const ObjectPhrase& object,
                                               const std::vector<SceneObject>& scene,
                                               const Lexicon& lexicon);

}  // namespace contrast
}  // namespace ftncfm
