#include "ftncfm_contrast/scene_resolution.h"

namespace ftncfm {
namespace contrast {

std::vector<SceneObject> sceneObjects(const sim::SceneSpec& spec) {
  std::vector<SceneObject> objects;
  for (const auto& o : spec.objects) objects.push_back({o.name, o.shape, o.color});
  return objects;
}

Expected<sim::ObjectSpec, std::string> resolveSceneObject(const ObjectPhrase& phrase,
                                                          const sim::SceneSpec& spec,
                                                          const Lexicon& lexicon) {
  const auto match = matchSceneObject(phrase, sceneObjects(spec), lexicon);
  if (!match.ok()) return match.error();
  return spec.objects[match.value()];
}

}  // namespace contrast
}  // namespace ftncfm
