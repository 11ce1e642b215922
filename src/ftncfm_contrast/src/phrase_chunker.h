// First pass of the parser: the normalized words grouped into chunks, each a clause-level phrase
// (verb, relation, conjunction, ...) or a noun-phrase run. Internal to the parser.
#pragma once

#include <string>
#include <vector>

#include "ftncfm_contrast/instruction_parse.h"
#include "ftncfm_contrast/lexicon.h"

namespace ftncfm {
namespace contrast {

enum class ChunkKind {
  kNounPhrase,
  kVerb,
  kRelation,
  kSource,
  kInstrument,
  kManner,
  kConjunction,
  kConnector,
  kPronoun,
};

struct Chunk {
  ChunkKind kind = ChunkKind::kNounPhrase;
  Span span;
  std::string text;         // the normalized words
  bool possessive = false;  // a noun phrase that owns the next one ("the cabinet's")
};

// Filler and particles are dropped. Ties between a clause reading and a noun-phrase reading of
// the same length go to the clause, except right after an article or attribute ("the open
// drawer"), where a noun phrase has begun and still lacks its noun.
std::vector<Chunk> chunkInstruction(const std::vector<Token>& tokens, const Lexicon& lexicon);

}  // namespace contrast
}  // namespace ftncfm
