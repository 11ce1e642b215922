#include "ftncfm_contrast/counterexample_template.h"

#include <stdexcept>

#include "templates/templates.h"

namespace ftncfm {
namespace contrast {

std::string CounterexampleTemplate::applicable(const TemplateContext& context) const {
  if (context.key_object.empty()) return "no key object was resolved for the instruction";
  if (!context.scene.hasObject(context.key_object))
    return "the scene has no object '" + context.key_object + "'";
  return "";
}

const sim::ObjectSpec& keyObject(const TemplateContext& context, const std::string& name) {
  if (!context.scene.hasObject(context.key_object))
    throw std::invalid_argument(name + ": the scene has no key object '" + context.key_object +
                                "'");
  return context.scene.object(context.key_object);
}

const std::vector<std::string>& templateNames() {
  static const std::vector<std::string> names = {"substitution", "scale", "position", "color",
                                                 "twin"};
  return names;
}

std::unique_ptr<CounterexampleTemplate> makeTemplate(const std::string& name) {
  if (name == "substitution") return makeSubstitutionTemplate();
  if (name == "scale") return makeScaleTemplate();
  if (name == "position") return makePositionTemplate();
  if (name == "color") return makeColorTemplate();
  if (name == "twin") return makeTwinTemplate();
  std::string known;
  for (const auto& n : templateNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown counterexample template '" + name + "' (known: " + known +
                              ")");
}

std::vector<std::string> templateOrder(const InstructionParse& parse) {
  const bool spatial = !parse.relation.empty() && parse.relation != "touch";
  std::vector<std::string> order =
      spatial ? std::vector<std::string>{"position", "substitution", "scale"}
              : std::vector<std::string>{"substitution", "scale", "position"};
  if (!parse.key.color.empty()) order.push_back("color");
  order.push_back("twin");
  return order;
}

}  // namespace contrast
}  // namespace ftncfm
