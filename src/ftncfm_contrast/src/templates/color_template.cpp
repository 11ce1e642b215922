// Color change (beyond the paper): the key object recolored to a palette color the instruction's
// color word does not name and no other object of its shape has; its identity (name) stays.
#include <stdexcept>

#include "ftncfm_sim/object_catalog.h"
#include "ftncfm_sim/scene_edit.h"
#include "ftncfm_sim/seeded_random.h"
#include "templates/templates.h"

namespace ftncfm {
namespace contrast {

namespace {

class ColorTemplate : public CounterexampleTemplate {
 public:
  std::string name() const override { return "color"; }

  std::string applicable(const TemplateContext& c) const override {
    std::string why = CounterexampleTemplate::applicable(c);
    if (!why.empty()) return why;
    if (c.parse.key.color.empty())
      return "the instruction names no color for '" + c.parse.key.noun +
             "', so any other color still fits it";
    if (candidates(c).empty()) return "no free palette color for '" + c.key_object + "'";
    return "";
  }

  TemplateEdit apply(const TemplateContext& c) const override {
    const std::string why = applicable(c);
    if (!why.empty()) throw std::invalid_argument("color: " + why);
    const auto colors = candidates(c);
    sim::SeededRandom rng(c.seed, "color");
    const std::string& color =
        colors[(rng.index(colors.size()) + static_cast<size_t>(c.variant)) % colors.size()];
    const sim::ObjectSpec& key = c.scene.object(c.key_object);
    return {sim::recolorObject(c.scene, key.name, color),
            "recolored " + key.name + " from " + key.color + " to " + color};
  }

 private:
  static std::vector<std::string> candidates(const TemplateContext& c) {
    const sim::ObjectSpec& key = c.scene.object(c.key_object);
    std::vector<std::string> out;
    for (const auto& color : sim::colorNames()) {
      if (color == key.color || color == c.parse.key.color ||
          c.lexicon.color(color) == c.parse.key.color)
        continue;
      bool taken = false;  // another object of the key's shape in that color would be a twin
      for (const auto& o : c.scene.objects)
        taken = taken || (o.name != key.name && o.shape == key.shape && o.color == color);
      if (!taken) out.push_back(color);
    }
    return out;
  }
};

}  // namespace

std::unique_ptr<CounterexampleTemplate> makeColorTemplate() {
  return std::make_unique<ColorTemplate>();
}

}  // namespace contrast
}  // namespace ftncfm
