// The parse as JSON, for services, logs and test messages.
#pragma once

#include <nlohmann/json.hpp>

#include "ftncfm_contrast/instruction_parse.h"

namespace ftncfm {
namespace contrast {

// {"noun", "color", "size", "material", "position", "part", "modifiers", "plural", "effector",
//  "words"}: "words" is the whole phrase as it stands in the normalized instruction.
nlohmann::json toJson(const ObjectPhrase& object, const InstructionParse& parse);
// {"instruction", "normalized", "action", "verbs", "key", "relation", "relation_words",
//  "relation_implied", and "reference", "reference2", "source", "instrument" when present}.
nlohmann::json toJson(const InstructionParse& parse);
nlohmann::json toJson(const ParseError& error);  // {"error": kind, "reason"}

}  // namespace contrast
}  // namespace ftncfm
