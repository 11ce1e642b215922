#include "ftncfm_contrast/parse_json.h"

namespace ftncfm {
namespace contrast {

nlohmann::json toJson(const ObjectPhrase& o, const InstructionParse& parse) {
  return {{"noun", o.noun},           {"color", o.color},
          {"size", o.size},           {"material", o.material},
          {"position", o.position},   {"part", o.part},
          {"modifiers", o.modifiers}, {"plural", o.plural},
          {"effector", o.effector},   {"words", parse.words(o.span)}};
}

nlohmann::json toJson(const InstructionParse& p) {
  nlohmann::json verbs = nlohmann::json::array();
  for (const auto& s : p.verb_spans) verbs.push_back(p.words(s));
  nlohmann::json j = {{"instruction", p.instruction},
                      {"normalized", p.normalized()},
                      {"action", p.action},
                      {"verbs", verbs},
                      {"key", toJson(p.key, p)},
                      {"relation", p.relation},
                      {"relation_words", p.words(p.relation_span)},
                      {"relation_implied", p.relation_implied}};
  if (p.reference) j["reference"] = toJson(*p.reference, p);
  if (p.reference2) j["reference2"] = toJson(*p.reference2, p);
  if (p.source) j["source"] = toJson(*p.source, p);
  if (p.instrument) j["instrument"] = toJson(*p.instrument, p);
  if (!p.manner_span.empty()) j["manner_words"] = p.words(p.manner_span);
  return j;
}

nlohmann::json toJson(const ParseError& e) {
  return {{"error", toString(e.kind)}, {"reason", e.reason}};
}

}  // namespace contrast
}  // namespace ftncfm
