#include "ftncfm_contrast/instruction_parse.h"

namespace ftncfm {
namespace contrast {

std::string toString(ParseErrorKind kind) {
  switch (kind) {
    case ParseErrorKind::kEmpty:
      return "empty";
    case ParseErrorKind::kNoObject:
      return "no_object";
    case ParseErrorKind::kNoAction:
      return "no_action";
    case ParseErrorKind::kMissingReference:
      return "missing_reference";
    case ParseErrorKind::kUnresolvedPronoun:
      return "unresolved_pronoun";
    case ParseErrorKind::kMultipleObjects:
      return "multiple_objects";
    case ParseErrorKind::kMultipleRelations:
      return "multiple_relations";
    case ParseErrorKind::kMultipleActions:
      return "multiple_actions";
    case ParseErrorKind::kTooLong:
      return "too_long";
    case ParseErrorKind::kInternal:
      return "internal";
  }
  return "internal";
}

}  // namespace contrast
}  // namespace ftncfm
