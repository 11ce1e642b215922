// Normalization of an instruction into lower-case word tokens that remember where they stand in
// the original text, so a counterexample can replace one word group and keep the rest verbatim.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace ftncfm {
namespace contrast {

struct Token {
  std::string text;   // lower-case ASCII letters and digits only
  size_t offset = 0;  // byte offset of the word in the original text
  size_t length = 0;  // bytes of the word in the original text
  bool break_before =
      false;  // punctuation (, ; : . ! ? brackets) stands between it and the last token
  bool possessive = false;  // the word ended in 's ("cabinet's"); the 's is not part of the token
};

// Words are maximal runs of ASCII letters and digits; an apostrophe inside a word is dropped
// ("don't" -> "dont", "I'd" -> "id"), a trailing 's marks a possessive; every other byte,
// including any non-ASCII byte, separates words. Never throws on any input bytes.
std::vector<Token> tokenize(const std::string& text);

// The token texts joined by single spaces.
std::string joinTokens(const std::vector<Token>& tokens, size_t begin, size_t end);

// A lexicon key in the same normal form the parser matches against ("Left-hand" -> "left hand").
std::string normalizePhrase(const std::string& text);

}  // namespace contrast
}  // namespace ftncfm
