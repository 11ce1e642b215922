#include "noun_phrase.h"

#include <algorithm>

namespace ftncfm {
namespace contrast {

namespace {

struct Piece {
  Span span;
  uint32_t classes = 0;  // 0: a word in no list
  std::string text;
};

bool nounish(const Piece& p) { return p.classes == 0 || (p.classes & kNounClasses); }

// An unknown word or a plain noun continues a compound noun ("alphabet soup", "toy car"); a word
// that can be an attribute ("orange", "glass") is one when something follows it.
bool compoundPart(const Piece& p) {
  return p.classes == 0 || ((p.classes & kNounClasses) && !(p.classes & kAttributeClasses));
}

std::string describe(uint32_t classes) {
  if (classes & kColor) return "a color";
  if (classes & kSize) return "a size";
  if (classes & kMaterial) return "a material";
  if (classes & kPosition) return "a position";
  return "an adjective";
}

// Each piece before the noun: the first of color, size, material, position it can be that is
// still free, else a modifier, listed or not ("shiny").
void setAttributes(const std::vector<Piece>& pieces, size_t count, const Lexicon& lexicon,
                   ObjectPhrase& o) {
  for (size_t k = 0; k < count; ++k) {
    const Piece& p = pieces[k];
    if ((p.classes & kColor) && o.color.empty()) {
      o.color = lexicon.color(p.text);
      o.color_span = p.span;
    } else if ((p.classes & kSize) && o.size.empty()) {
      o.size = lexicon.size(p.text);
      o.size_span = p.span;
    } else if ((p.classes & kMaterial) && o.material.empty()) {
      o.material = lexicon.material(p.text);
      o.material_span = p.span;
    } else if ((p.classes & kPosition) && o.position.empty()) {
      o.position = lexicon.position(p.text);
      o.position_span = p.span;
    } else {
      o.modifiers.push_back(p.text);
    }
  }
}

}  // namespace

NounPhrase analyzeNounPhrase(const std::vector<Token>& tokens, const Span& span,
                             const Lexicon& lexicon) {
  NounPhrase result;
  result.object.span = span;
  size_t i = span.begin;
  while (i < span.end && (lexicon.classesOf(tokens[i].text) & kDeterminer)) ++i;
  if (i == span.end) {
    result.determiners_only = true;
    result.reason = "'" + joinTokens(tokens, span.begin, span.end) + "' names no object";
    return result;
  }
  result.content = Span{i, span.end};

  // Longest lexicon phrase first, within the noun-phrase classes.
  std::vector<Piece> pieces;
  while (i < span.end) {
    Piece p;
    const size_t longest = std::min(lexicon.maxPhraseTokens(), span.end - i);
    for (size_t n = longest; n >= 1; --n) {
      const std::string text = joinTokens(tokens, i, i + n);
      const uint32_t cls = lexicon.classesOf(text) & (kAttributeClasses | kNounClasses);
      if (cls || n == 1) {
        p = {Span{i, i + n}, cls, text};
        break;
      }
    }
    pieces.push_back(p);
    i = p.span.end;
  }

  const size_t last = pieces.size() - 1;
  ObjectPhrase& o = result.object;
  if (!nounish(pieces[last])) {
    result.reason = "no object noun in '" + joinTokens(tokens, span.begin, span.end) + "': '" +
                    pieces[last].text + "' is " + describe(pieces[last].classes);
    result.attributes_only = true;
    setAttributes(pieces, pieces.size(), lexicon, o);
    return result;
  }
  size_t first = last;
  while (first > 0 && compoundPart(pieces[first - 1])) --first;

  o.noun_span = Span{pieces[first].span.begin, pieces[last].span.end};
  // Only the last word carries the plural ("toy cars" -> "toy car").
  const size_t head_begin = pieces[last].span.begin;
  const size_t last_word = pieces[last].span.end - 1;
  const auto [singular_word, plural] = lexicon.singular(tokens[last_word].text);
  o.plural = plural;
  const std::string head_prefix = joinTokens(tokens, head_begin, last_word);
  const std::string head = head_prefix.empty() ? singular_word : head_prefix + " " + singular_word;
  const std::string compound_prefix = joinTokens(tokens, o.noun_span.begin, head_begin);
  const std::string whole = compound_prefix.empty() ? head : compound_prefix + " " + head;
  if (lexicon.canonicalNoun(whole) != whole) {
    o.noun = lexicon.canonicalNoun(whole);  // a listed compound ("coffee mug" -> "cup")
  } else {
    const std::string canonical_head = lexicon.canonicalNoun(head);
    o.noun = compound_prefix.empty() ? canonical_head : compound_prefix + " " + canonical_head;
  }
  o.effector = lexicon.isEffector(o.noun) || lexicon.isEffector(whole);

  setAttributes(pieces, first, lexicon, o);
  result.ok = true;
  return result;
}

}  // namespace contrast
}  // namespace ftncfm
