// Size scaling (the paper's second template): the key object scaled by a large factor, first up
// when the enlarged object fits where it is (clear of the other objects and the gripper), else
// down, the other factor as the next variant; it stays on its support.
#include <cstdio>
#include <stdexcept>

#include "ftncfm_sim/scene_edit.h"
#include "templates/scene_geometry.h"
#include "templates/templates.h"

namespace ftncfm {
namespace contrast {

namespace {

class ScaleTemplate : public CounterexampleTemplate {
 public:
  std::string name() const override { return "scale"; }

  TemplateEdit apply(const TemplateContext& c) const override {
    const sim::ObjectSpec& key = keyObject(c, name());
    const TemplateParams& p = c.params;
    if (!(p.scale_up > 1.0) || !(p.scale_down > 0.0 && p.scale_down < 1.0))
      throw std::invalid_argument("scale: scale_up must be > 1 and scale_down in (0, 1), got " +
                                  std::to_string(p.scale_up) + " and " +
                                  std::to_string(p.scale_down));
    const auto occupied = occupiedSpace(c.scene, c.joint_positions, key.name);
    sim::SceneSpec up = sim::scaleObject(c.scene, key.name, p.scale_up);
    const sim::ObjectSpec& enlarged = up.object(key.name);
    std::string why_not_up;
    if (const Occupied* o = firstOverlap(occupiedBy(enlarged), occupied, p.clearance))
      why_not_up = "enlarged it would overlap " + o->what;
    else if (!inPlacementArea(enlarged, enlarged.pos[0], enlarged.pos[1]))
      why_not_up = "enlarged it would leave the placement area";
    // Variant 0: up when it fits, else down; variant 1: the other one (the simulator decides).
    const bool prefer_up = why_not_up.empty();
    const bool use_up = (c.variant % 2 == 0) == prefer_up;
    if (use_up) return {up, describe(key, p.scale_up, "")};
    return {sim::scaleObject(c.scene, key.name, p.scale_down),
            describe(key, p.scale_down, prefer_up ? "" : " (" + why_not_up + ")")};
  }

 private:
  static std::string describe(const sim::ObjectSpec& key, double factor, const std::string& why) {
    char text[160];
    std::snprintf(text, sizeof(text), "scaled %s by %.2f (footprint radius %.3f -> %.3f m)%s",
                  key.name.c_str(), factor, key.footprintRadius(), key.footprintRadius() * factor,
                  why.c_str());
    return text;
  }
};

}  // namespace

std::unique_ptr<CounterexampleTemplate> makeScaleTemplate() {
  return std::make_unique<ScaleTemplate>();
}

}  // namespace contrast
}  // namespace ftncfm
