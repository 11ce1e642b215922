// Position change (the paper's third template): the key object moved to a reachable,
// collision-free place on the table, at least min_displacement away, where the instruction's
// spatial relation to its reference does not hold.
#include <cmath>
#include <stdexcept>

#include "ftncfm_sim/scene_edit.h"
#include "ftncfm_sim/success.h"
#include "templates/scene_geometry.h"
#include "templates/templates.h"

namespace ftncfm {
namespace contrast {

namespace {

sim::Pose poseOf(const sim::ObjectSpec& o) { return sim::Pose{o.pos, o.quat}; }

class PositionTemplate : public CounterexampleTemplate {
 public:
  std::string name() const override { return "position"; }

  std::string applicable(const TemplateContext& c) const override {
    std::string why = CounterexampleTemplate::applicable(c);
    if (!why.empty() || !hasGeometricRelation(c)) return why;
    if (c.reference_object.empty() || !c.scene.hasObject(c.reference_object))
      return "the relation '" + c.parse.relation + "' has no reference object in the scene";
    try {
      const sim::ObjectSpec& key = c.scene.object(c.key_object);
      const sim::ObjectSpec& ref = c.scene.object(c.reference_object);
      sim::relationHolds(c.parse.relation, key, poseOf(key), ref, poseOf(ref));
    } catch (const std::invalid_argument&) {
      return "no geometric test for the relation '" + c.parse.relation + "'";
    }
    return "";
  }

  TemplateEdit apply(const TemplateContext& c) const override {
    const std::string why = applicable(c);
    if (!why.empty()) throw std::invalid_argument("position: " + why);
    const sim::ObjectSpec& key = c.scene.object(c.key_object);
    const bool relation = hasGeometricRelation(c);
    const auto accept = [&](double x, double y) {
      if (std::hypot(x - key.pos[0], y - key.pos[1]) < c.params.min_displacement) return false;
      if (!relation) return true;
      const sim::ObjectSpec& ref = c.scene.object(c.reference_object);
      sim::Pose moved = poseOf(key);
      moved.pos = {{x, y, key.restHeight()}};
      return !sim::relationHolds(c.parse.relation, key, moved, ref, poseOf(ref));
    };
    const auto place = findFreePlace(key, occupiedSpace(c.scene, c.joint_positions, key.name),
                                     c.params.clearance, accept, c.params.placement_tries, c.seed);
    if (!place)
      throw std::runtime_error(
          "position: no reachable, collision-free place for '" + key.name + "' at least " +
          std::to_string(c.params.min_displacement) + " m from it" +
          (relation ? " where '" + c.parse.relation + " " + c.reference_object + "' is false"
                    : std::string()) +
          " (" + std::to_string(c.params.placement_tries) + " candidates tried)");
    const auto& xy = *place;
    return {sim::moveObject(c.scene, key.name, xy[0], xy[1]),
            "moved " + key.name + " from " + formatPlace(key.pos[0], key.pos[1]) + " to " +
                formatPlace(xy[0], xy[1])};
  }

 private:
  // "touch" (reach) has no geometric part: any other place contradicts it through the expert.
  static bool hasGeometricRelation(const TemplateContext& c) {
    return !c.parse.relation.empty() && c.parse.relation != "touch";
  }
};

}  // namespace

std::unique_ptr<CounterexampleTemplate> makePositionTemplate() {
  return std::make_unique<PositionTemplate>();
}

}  // namespace contrast
}  // namespace ftncfm
