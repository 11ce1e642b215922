// Analysis of one noun-phrase chunk ("the small red block"): articles, attributes and the
// (possibly compound, possibly unknown) head noun. Internal to the parser.
#pragma once

#include <string>
#include <vector>

#include "ftncfm_contrast/instruction_parse.h"
#include "ftncfm_contrast/lexicon.h"

namespace ftncfm {
namespace contrast {

struct NounPhrase {
  bool ok = false;
  ObjectPhrase object;
  std::string reason;             // why there is no object noun, when !ok
  bool determiners_only = false;  // "the", "all" (as in "all of the cubes")
  bool attributes_only = false;   // "the yellow" (as in "the yellow and white mug"): attributes set
  Span content;                   // the words after the articles ("top drawer" of "the top drawer")
};

NounPhrase analyzeNounPhrase(const std::vector<Token>& tokens, const Span& span,
                             const Lexicon& lexicon);

}  // namespace contrast
}  // namespace ftncfm
