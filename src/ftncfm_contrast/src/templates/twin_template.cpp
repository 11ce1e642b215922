// Distractor twin (beyond the paper): a second object identical to the key object (shape, size,
// color, orientation) on a free, reachable place, so the instruction's reference is ambiguous.
#include <cmath>
#include <stdexcept>

#include "templates/scene_geometry.h"
#include "templates/templates.h"

namespace ftncfm {
namespace contrast {

namespace {

class TwinTemplate : public CounterexampleTemplate {
 public:
  std::string name() const override { return "twin"; }

  std::string applicable(const TemplateContext& c) const override {
    std::string why = CounterexampleTemplate::applicable(c);
    if (!why.empty()) return why;
    if (c.scene.hasObject(twinName(c))) return "the scene already has a '" + twinName(c) + "'";
    return "";
  }

  TemplateEdit apply(const TemplateContext& c) const override {
    const std::string why = applicable(c);
    if (!why.empty()) throw std::invalid_argument("twin: " + why);
    const sim::ObjectSpec& key = c.scene.object(c.key_object);
    const auto accept = [&](double x, double y) {
      return std::hypot(x - key.pos[0], y - key.pos[1]) >= c.params.min_displacement;
    };
    const auto place = findFreePlace(key, occupiedSpace(c.scene, c.joint_positions, ""),
                                     c.params.clearance, accept, c.params.placement_tries, c.seed);
    if (!place)
      throw std::runtime_error("twin: no reachable, collision-free place for a twin of '" +
                               key.name + "' (" + std::to_string(c.params.placement_tries) +
                               " candidates tried)");
    sim::SceneSpec spec = c.scene;
    sim::ObjectSpec twin = key;
    twin.name = twinName(c);
    twin.pos = {{(*place)[0], (*place)[1], key.restHeight()}};
    spec.objects.push_back(twin);
    spec.validate();
    return {spec, "added " + twin.name + ", a twin of " + key.name + ", at " +
                      formatPlace(twin.pos[0], twin.pos[1])};
  }

 private:
  static std::string twinName(const TemplateContext& c) { return c.key_object + "_twin"; }
};

}  // namespace

std::unique_ptr<CounterexampleTemplate> makeTwinTemplate() {
  return std::make_unique<TwinTemplate>();
}

}  // namespace contrast
}  // namespace ftncfm
