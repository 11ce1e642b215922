#include "ftncfm_contrast/scene_match.h"

#include "ftncfm_contrast/tokenizer.h"

namespace ftncfm {
namespace contrast {

namespace {

const char kGenericNoun[] = "object";

std::string underscored(std::string s) {
  for (char& c : s)
    if (c == ' ') c = '_';
  return s;
}

// "white_bowl" -> "bowl": the name's last word, for scenes whose shape names differ from nouns.
std::string nameNoun(const std::string& name) {
  const size_t u = name.rfind('_');
  return normalizePhrase(u == std::string::npos ? name : name.substr(u + 1));
}

}  // namespace

std::string sceneObjectName(const ObjectPhrase& o) {
  return underscored(o.color.empty() ? o.noun : o.color + " " + o.noun);
}

Expected<size_t, std::string> matchSceneObject(const ObjectPhrase& object,
                                               const std::vector<SceneObject>& scene,
                                               const Lexicon& lexicon) {
  std::vector<size_t> matches;
  for (size_t i = 0; i < scene.size(); ++i) {
    const SceneObject& s = scene[i];
    const bool noun = object.noun == kGenericNoun ||
                      lexicon.canonicalNoun(normalizePhrase(s.shape)) == object.noun ||
                      lexicon.canonicalNoun(nameNoun(s.name)) == object.noun;
    const bool color = object.color.empty() ||
                       lexicon.color(normalizePhrase(s.color)) == object.color ||
                       normalizePhrase(s.color) == object.color;
    if (noun && color) matches.push_back(i);
  }
  const std::string what = object.color.empty() ? object.noun : object.color + " " + object.noun;
  if (matches.empty()) return std::string("no scene object is a " + what);
  if (matches.size() > 1) {
    std::string names;
    for (size_t i : matches) names += (names.empty() ? "" : ", ") + scene[i].name;
    return std::string("'" + what + "' is ambiguous in the scene: " + names);
  }
  return matches.front();
}

}  // namespace contrast
}  // namespace ftncfm
