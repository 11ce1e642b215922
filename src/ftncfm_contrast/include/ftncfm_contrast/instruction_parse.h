// What the instruction parser finds: the action, the key object, the spatial relation and its
// reference objects, each with the span of words it came from, or why nothing could be found.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "ftncfm_contrast/tokenizer.h"

namespace ftncfm {
namespace contrast {

// Half-open range [begin, end) of token indices in InstructionParse::tokens.
struct Span {
  size_t begin = 0;
  size_t end = 0;
  bool empty() const { return end <= begin; }
  size_t size() const { return empty() ? 0 : end - begin; }
  bool operator==(const Span& o) const { return begin == o.begin && end == o.end; }
  bool operator!=(const Span& o) const { return !(*this == o); }
};

struct ObjectPhrase {
  std::string noun;   // canonical singular, via synonyms ("blocks" -> "cube"); may be several words
  std::string color;  // canonical ("grey" -> "gray"); "" when not named
  std::string size;   // "small", "large", ...
  std::string material;  // "wood", "metal", ...
  std::string position;  // a position word on the object itself: "left" in "the left drawer"
  std::string
      part;  // the named part of the object: "top drawer" in "the top drawer of the cabinet"
  std::vector<std::string> modifiers;  // other words before the noun ("shiny", "open")
  bool plural = false;
  bool effector = false;  // the robot's own gripper, hand or arm

  Span span;  // the whole phrase, articles and part included
  Span noun_span, color_span, size_span, material_span, position_span, part_span;
};

struct InstructionParse {
  std::string instruction;       // as given
  std::vector<Token> tokens;     // normalized words; every Span indexes these
  std::string action;            // canonical: "pick_place", "push", "reach", "open", ...
  std::vector<Span> verb_spans;  // each verb in order ("pick up", "put"); empty for a verbless goal
  ObjectPhrase key;
  std::string relation;  // canonical: "left_of", ..., "touch"; "" when none
  Span relation_span;    // the relation words; empty when the verb implies the relation
  bool relation_implied =
      false;  // "touch the cube", "move the gripper to the cube": no relation words
  std::optional<ObjectPhrase> reference;
  std::optional<ObjectPhrase> reference2;  // the second reference of "between"
  std::optional<ObjectPhrase> source;      // "from the drawer", "out of the box"
  std::optional<ObjectPhrase> instrument;  // "with the sponge"
  Span manner_span;                        // "by pushing it"

  std::string normalized() const { return joinTokens(tokens, 0, tokens.size()); }
  std::string words(const Span& s) const { return joinTokens(tokens, s.begin, s.end); }
};

enum class ParseErrorKind {
  kEmpty,              // no words at all
  kNoObject,           // no object noun where one is needed
  kNoAction,           // neither an action verb nor a spatial relation
  kMissingReference,   // a relation without its reference object(s)
  kUnresolvedPronoun,  // "it" with no earlier object to refer to
  kMultipleObjects,    // several key objects ("the cup and the plate")
  kMultipleRelations,  // several spatial relations for one key object
  kMultipleActions,    // several actions that no compound_actions rule combines
  kTooLong,            // beyond the parser's input limit
  kInternal,           // a bug: an exception inside the parser, caught and reported
};

// "empty", "no_object", ... (the names the test data uses).
std::string toString(ParseErrorKind kind);

struct ParseError {
  ParseErrorKind kind = ParseErrorKind::kInternal;
  std::string reason;  // human-readable, names the words concerned
};

}  // namespace contrast
}  // namespace ftncfm
