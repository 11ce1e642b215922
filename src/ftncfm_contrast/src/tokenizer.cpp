#include "ftncfm_contrast/tokenizer.h"

#include <cstring>

namespace ftncfm {
namespace contrast {

namespace {

bool isWordByte(unsigned char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9');
}

char lower(unsigned char c) {
  return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c;
}

bool isBreakByte(unsigned char c) { return c != 0 && std::strchr(",;:.!?()[]{}", c) != nullptr; }

// Length of an apostrophe at i: ASCII ' or the UTF-8 right single quotation mark (U+2019).
size_t apostropheAt(const std::string& s, size_t i) {
  if (s[i] == '\'') return 1;
  if (i + 2 < s.size() && static_cast<unsigned char>(s[i]) == 0xE2 &&
      static_cast<unsigned char>(s[i + 1]) == 0x80 && static_cast<unsigned char>(s[i + 2]) == 0x99)
    return 3;
  return 0;
}

// "let's", "it's", "that's" are contractions, not possessives: they join into one word ("lets").
bool isContractionStem(const std::string& word) {
  static const char* const kStems[] = {"it",   "let", "that", "there", "here",
                                       "what", "he",  "she",  "who"};
  for (const char* stem : kStems)
    if (word == stem) return true;
  return false;
}

}  // namespace

std::vector<Token> tokenize(const std::string& text) {
  std::vector<Token> tokens;
  bool pending_break = false;
  size_t i = 0;
  const size_t n = text.size();
  while (i < n) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (!isWordByte(c)) {
      if (isBreakByte(c) && !tokens.empty()) pending_break = true;
      ++i;
      continue;
    }
    Token t;
    t.offset = i;
    t.break_before = pending_break;
    pending_break = false;
    size_t end = i;  // one past the last byte that belongs to the word
    while (i < n) {
      if (isWordByte(static_cast<unsigned char>(text[i]))) {
        t.text.push_back(lower(static_cast<unsigned char>(text[i])));
        end = ++i;
        continue;
      }
      const size_t a = apostropheAt(text, i);
      if (a == 0 || i + a >= n || !isWordByte(static_cast<unsigned char>(text[i + a]))) break;
      const bool s_follows = lower(static_cast<unsigned char>(text[i + a])) == 's';
      const bool word_ends =
          i + a + 1 >= n || !isWordByte(static_cast<unsigned char>(text[i + a + 1]));
      if (s_follows && word_ends && !isContractionStem(t.text)) {
        // "cabinet's": the owner is the token, the 's only marks it.
        t.possessive = true;
        i += a + 1;
        break;
      }
      i += a;  // "don't": the apostrophe joins the word
    }
    t.length = end - t.offset;
    tokens.push_back(std::move(t));
  }
  return tokens;
}

std::string joinTokens(const std::vector<Token>& tokens, size_t begin, size_t end) {
  std::string out;
  for (size_t i = begin; i < end && i < tokens.size(); ++i) {
    if (!out.empty()) out += ' ';
    out += tokens[i].text;
  }
  return out;
}

std::string normalizePhrase(const std::string& text) {
  const auto tokens = tokenize(text);
  return joinTokens(tokens, 0, tokens.size());
}

}  // namespace contrast
}  // namespace ftncfm
