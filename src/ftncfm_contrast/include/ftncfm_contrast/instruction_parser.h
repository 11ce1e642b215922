// A rule-based parser of manipulation instructions ("Could you place the small red block to the
// left of the plate?"), driven by a Lexicon. See docs/parsing.md for the grammar.
#pragma once

#include <cstddef>
#include <string>
#include <utility>

#include "ftncfm_contrast/expected.h"
#include "ftncfm_contrast/instruction_parse.h"
#include "ftncfm_contrast/lexicon.h"

namespace ftncfm {
namespace contrast {

using ParseResult = Expected<InstructionParse, ParseError>;

class InstructionParser {
 public:
  // Longer input is refused (kTooLong) so a parse stays cheap on any input.
  static constexpr size_t kMaxInstructionBytes = 4096;

  explicit InstructionParser(Lexicon lexicon) : lexicon_(std::move(lexicon)) {}

  // Never throws: bad input, and even an internal error, comes back as a ParseError.
  ParseResult parse(const std::string& instruction) const;

  const Lexicon& lexicon() const { return lexicon_; }

 private:
  Lexicon lexicon_;
};

}  // namespace contrast
}  // namespace ftncfm
