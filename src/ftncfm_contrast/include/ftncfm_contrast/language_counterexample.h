// A counterexample that needs no simulator (issue 11 item 4, for recordings without a scene spec):
// keep V, S and A, and swap exactly one word group of the instruction (the key object's noun, one
// of its attributes, or the relation) for another one that the data set's own instructions use.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "ftncfm_contrast/expected.h"
#include "ftncfm_contrast/instruction_parse.h"

namespace ftncfm {
namespace contrast {

enum class SwapGroup { kKeyNoun, kKeyColor, kKeySize, kKeyMaterial, kRelation };

std::string toString(
    SwapGroup group);  // "key_noun", "key_color", "key_size", "key_material", "relation"
std::optional<SwapGroup> swapGroupFromString(const std::string& name);
const std::vector<SwapGroup>& allSwapGroups();

// One way the data set words a group: canonical value and the words used for it.
struct VocabularyEntry {
  std::string canonical;  // "cube", "red", "left_of"
  std::string words;      // "block", "red", "to the left of" (normalized)
  bool plural = false;    // for nouns: the words are a plural
  bool operator<(const VocabularyEntry& o) const;
  bool operator==(const VocabularyEntry& o) const;
};

// Sorted, without duplicates, per group.
struct Vocabulary {
  std::map<SwapGroup, std::vector<VocabularyEntry>> entries;
  bool contains(SwapGroup group, const std::string& words) const;
};

// The vocabulary of a data set: the nouns and attributes of every key and reference object and
// every relation worded in the instruction (relations implied by a verb have no words to reuse;
// "between", which takes two references, is left out so a swap keeps the sentence's structure).
Vocabulary collectVocabulary(const std::vector<InstructionParse>& parses);

struct LanguageCounterexample {
  std::string instruction;  // the original text with the group's words replaced, all else verbatim
  SwapGroup group = SwapGroup::kKeyNoun;
  Span span;                   // the replaced words, as token indices of the original parse
  std::string original_words;  // normalized
  std::string original_canonical;
  std::string replacement_words;
  std::string replacement_canonical;
};

enum class CounterexampleErrorKind {
  kNoSuchGroup,    // the instruction has no words for the group (no color named, implied relation)
  kNoAlternative,  // the vocabulary has no other value for the group
};

struct CounterexampleError {
  CounterexampleErrorKind kind = CounterexampleErrorKind::kNoSuchGroup;
  std::string reason;
};

// Picks the replacement among the vocabulary's entries for `group` whose canonical value differs
// from the original's (for a noun: also from every other object of the instruction, and of the
// same number), deterministically from `seed`.
Expected<LanguageCounterexample, CounterexampleError> makeLanguageCounterexample(
    const InstructionParse& parse, const Vocabulary& vocabulary, SwapGroup group, uint64_t seed);

// The groups makeLanguageCounterexample can swap for this parse, in allSwapGroups() order.
std::vector<SwapGroup> swappableGroups(const InstructionParse& parse, const Vocabulary& vocabulary);

}  // namespace contrast
}  // namespace ftncfm
