#include "phrase_chunker.h"

#include <algorithm>

namespace ftncfm {
namespace contrast {

namespace {

// A lexicon phrase may not run across punctuation or out of a possessive ("cabinet's top").
size_t longestSpan(const std::vector<Token>& tokens, size_t i, size_t max_tokens) {
  size_t n = 1;
  while (n < max_tokens && i + n < tokens.size() && !tokens[i + n].break_before &&
         !tokens[i + n - 1].possessive)
    ++n;
  return n;
}

// The clause reading of a phrase, most specific first; filler loses to any other reading.
ChunkKind clauseKind(uint32_t cls, bool* skip) {
  *skip = false;
  if (cls & kManner) return ChunkKind::kManner;
  if (cls & kVerb) return ChunkKind::kVerb;
  if (cls & kRelation) return ChunkKind::kRelation;
  if (cls & kSource) return ChunkKind::kSource;
  if (cls & kInstrument) return ChunkKind::kInstrument;
  if (cls & kConjunction) return ChunkKind::kConjunction;
  if (cls & kConnector) return ChunkKind::kConnector;
  if (cls & kPronoun) return ChunkKind::kPronoun;
  *skip = true;  // particle or filler
  return ChunkKind::kNounPhrase;
}

bool isNumber(const std::string& word) {
  return !word.empty() && word.find_first_not_of("0123456789") == std::string::npos;
}

}  // namespace

std::vector<Chunk> chunkInstruction(const std::vector<Token>& tokens, const Lexicon& lexicon) {
  std::vector<Chunk> chunks;
  bool in_noun_phrase = false;    // the last chunk is a noun phrase still open for more words
  bool noun_phrase_open = false;  // ... and it has articles or attributes but no noun yet
  bool noun_phrase_has_content = false;
  auto closeNounPhrase = [&]() {
    in_noun_phrase = noun_phrase_open = noun_phrase_has_content = false;
  };

  size_t i = 0;
  while (i < tokens.size()) {
    // "10 cm", "two inches": a distance says how far, not what; skipping it keeps it out of the
    // noun phrase before it ("slide the cube 10 cm to the left of ...").
    if (i + 1 < tokens.size() && (lexicon.classesOf(tokens[i + 1].text) & kUnit) &&
        (isNumber(tokens[i].text) || (lexicon.classesOf(tokens[i].text) & kDeterminer))) {
      closeNounPhrase();
      i += 2;
      continue;
    }
    const size_t longest = longestSpan(tokens, i, lexicon.maxPhraseTokens());
    size_t clause_len = 0, np_len = 0;
    uint32_t clause_cls = 0, np_cls = 0;
    for (size_t n = longest; n >= 1 && (clause_len == 0 || np_len == 0); --n) {
      const uint32_t cls = lexicon.classesOf(joinTokens(tokens, i, i + n));
      // A determiner that is also a pronoun ("that") reads as a determiner here; one with no
      // noun after it becomes a pronoun below.
      if (clause_len == 0 && (cls & kClauseClasses) && !(cls & kDeterminer)) {
        clause_len = n;
        clause_cls = cls;
      }
      if (np_len == 0 && (cls & kNounPhraseClasses)) {
        np_len = n;
        np_cls = cls;
      }
    }
    const bool clause =
        clause_len > 0 && (clause_len > np_len || (clause_len == np_len && !noun_phrase_open));
    if (clause) {
      closeNounPhrase();
      bool skip = false;
      const ChunkKind kind = clauseKind(clause_cls, &skip);
      if (!skip)
        chunks.push_back({kind, Span{i, i + clause_len}, joinTokens(tokens, i, i + clause_len)});
      i += clause_len;
      continue;
    }
    const size_t n = std::max<size_t>(np_len, 1);
    const bool determiner = (np_cls & kDeterminer) != 0;
    const bool starts_new = !in_noun_phrase || tokens[i].break_before ||
                            (i > 0 && tokens[i - 1].possessive) ||
                            (determiner && noun_phrase_has_content);
    if (starts_new) {
      chunks.push_back({ChunkKind::kNounPhrase, Span{i, i}, ""});
      in_noun_phrase = true;
      noun_phrase_has_content = false;
    }
    Chunk& c = chunks.back();
    c.span.end = i + n;
    c.text = joinTokens(tokens, c.span.begin, c.span.end);
    c.possessive = tokens[i + n - 1].possessive;
    noun_phrase_has_content = noun_phrase_has_content || !determiner;
    noun_phrase_open = (np_cls & (kDeterminer | kAttributeClasses)) && !(np_cls & kNounClasses);
    i += n;
  }

  // "put that in the bowl": an article-like pronoun with no noun after it is the pronoun.
  for (auto& c : chunks) {
    if (c.kind != ChunkKind::kNounPhrase) continue;
    bool only_determiners = true;
    for (size_t k = c.span.begin; k < c.span.end; ++k)
      only_determiners = only_determiners && (lexicon.classesOf(tokens[k].text) & kDeterminer);
    if (only_determiners && lexicon.isPronoun(tokens[c.span.end - 1].text))
      c.kind = ChunkKind::kPronoun;
  }
  return chunks;
}

}  // namespace contrast
}  // namespace ftncfm
