// Substitution (the paper's first template): an object of another shape, and so another noun, in
// the key object's place, same pose and color; the instruction's noun then names nothing.
#include <algorithm>
#include <stdexcept>
#include <utility>

#include "ftncfm_sim/object_catalog.h"
#include "ftncfm_sim/scene_edit.h"
#include "ftncfm_sim/seeded_random.h"
#include "templates/scene_geometry.h"
#include "templates/templates.h"

namespace ftncfm {
namespace contrast {

namespace {

const std::vector<std::string> kShapes = {"cube", "cylinder", "sphere", "plate", "pad", "bowl"};
const char kGenericNoun[] = "object";

class SubstitutionTemplate : public CounterexampleTemplate {
 public:
  std::string name() const override { return "substitution"; }

  std::string applicable(const TemplateContext& c) const override {
    std::string why = CounterexampleTemplate::applicable(c);
    if (!why.empty()) return why;
    if (c.parse.key.noun == kGenericNoun)
      return "the instruction names no shape ('" + c.parse.key.noun +
             "'), so any other shape still fits it";
    if (candidates(c).empty())
      return "no other shape for '" + c.key_object + "' whose noun differs from '" +
             c.parse.key.noun + "' and whose name is free in the scene";
    return "";
  }

  TemplateEdit apply(const TemplateContext& c) const override {
    const sim::ObjectSpec& key = keyObject(c, name());
    std::vector<std::string> shapes = candidates(c);
    if (shapes.empty()) throw std::invalid_argument("substitution: " + applicable(c));
    // Seeded order, then shapes of the key's kind (graspable or not) first: the substitute keeps
    // the key's role in the scene and changes only what it is.
    sim::SeededRandom rng(c.seed, "substitution");
    for (size_t i = shapes.size(); i > 1; --i) std::swap(shapes[i - 1], shapes[rng.index(i)]);
    std::stable_partition(shapes.begin(), shapes.end(), [&](const std::string& s) {
      sim::ObjectSpec probe;
      probe.shape = s;
      return probe.graspable() == key.graspable();
    });
    // Shapes that fit where the key is first. Objects only: a grasped key has the gripper around
    // it, which the validation's contact check judges on the simulator; objects the key already
    // overlaps (a bowl it lies in) hold the substitute the same way.
    std::vector<Occupied> occupied;
    const Occupied here = occupiedBy(key);
    for (const auto& o : occupiedSpace(c.scene, {}, key.name))
      if (!firstOverlap(here, {o}, 0.0)) occupied.push_back(o);
    const size_t index = indexOf(c.scene, key.name);  // substituteObject edits in place
    std::vector<std::pair<sim::SceneSpec, std::string>> fitting;
    std::string last_overlap;
    for (const auto& shape : shapes) {
      sim::SceneSpec spec = sim::substituteObject(c.scene, key.name, shape);
      const sim::ObjectSpec& substitute = spec.objects[index];
      if (const Occupied* o = firstOverlap(occupiedBy(substitute), occupied, 0.0)) {
        last_overlap = "a " + shape + " there would overlap " + o->what;
        continue;
      }
      fitting.emplace_back(spec, "substituted " + key.name + " (" + key.shape + ") by " +
                                     substitute.name + " (" + shape + ")");
    }
    if (fitting.empty())
      throw std::runtime_error("substitution: no other shape fits in the place of '" + key.name +
                               "' (" + last_overlap + ")");
    const auto& chosen = fitting[static_cast<size_t>(c.variant) % fitting.size()];
    return {chosen.first, chosen.second};
  }

 private:
  static size_t indexOf(const sim::SceneSpec& scene, const std::string& name) {
    for (size_t i = 0; i < scene.objects.size(); ++i)
      if (scene.objects[i].name == name) return i;
    throw std::invalid_argument("substitution: the scene has no object '" + name + "'");
  }

  // Shapes whose noun differs from the instruction's and whose scene name is free.
  static std::vector<std::string> candidates(const TemplateContext& c) {
    std::vector<std::string> out;
    if (!c.scene.hasObject(c.key_object)) return out;
    const sim::ObjectSpec& key = c.scene.object(c.key_object);
    for (const auto& shape : kShapes) {
      if (shape == key.shape) continue;
      const std::string noun = sim::shapeNoun(shape);
      if (c.lexicon.canonicalNoun(noun) == c.parse.key.noun ||
          c.lexicon.canonicalNoun(shape) == c.parse.key.noun)
        continue;
      if (c.scene.hasObject(key.color + "_" + noun)) continue;
      out.push_back(shape);
    }
    return out;
  }
};

}  // namespace

std::unique_ptr<CounterexampleTemplate> makeSubstitutionTemplate() {
  return std::make_unique<SubstitutionTemplate>();
}

}  // namespace contrast
}  // namespace ftncfm
