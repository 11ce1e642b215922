#include "ftncfm_contrast/language_counterexample.h"

#include <algorithm>
#include <tuple>

namespace ftncfm {
namespace contrast {

namespace {

// Its two references make "between" a different sentence structure, not a swappable word.
const char kTwoReferenceRelation[] = "between";

// SplitMix64: the same choice for the same seed on every platform (std distributions differ).
uint64_t mix(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

struct GroupValue {
  std::string canonical;
  Span span;
};

GroupValue objectGroup(const ObjectPhrase& o, SwapGroup group) {
  switch (group) {
    case SwapGroup::kKeyNoun:
      return {o.noun, o.noun_span};
    case SwapGroup::kKeyColor:
      return {o.color, o.color_span};
    case SwapGroup::kKeySize:
      return {o.size, o.size_span};
    case SwapGroup::kKeyMaterial:
      return {o.material, o.material_span};
    case SwapGroup::kRelation:
      break;
  }
  return {};
}

GroupValue groupValue(const InstructionParse& p, SwapGroup group) {
  if (group == SwapGroup::kRelation)
    return p.relation_implied ? GroupValue{p.relation, Span{}}
                              : GroupValue{p.relation, p.relation_span};
  return objectGroup(p.key, group);
}

void addObject(const InstructionParse& p, const ObjectPhrase& o, Vocabulary& v) {
  for (SwapGroup g :
       {SwapGroup::kKeyNoun, SwapGroup::kKeyColor, SwapGroup::kKeySize, SwapGroup::kKeyMaterial}) {
    const GroupValue value = objectGroup(o, g);
    if (value.span.empty() || value.canonical.empty()) continue;
    v.entries[g].push_back(
        {value.canonical, p.words(value.span), g == SwapGroup::kKeyNoun && o.plural});
  }
}

// The other objects' nouns: swapping the key for one of them ("put the bowl in the bowl") would
// make a degenerate sentence, not a contradicting one.
std::vector<std::string> otherNouns(const InstructionParse& p) {
  std::vector<std::string> nouns;
  for (const auto* o : {&p.reference, &p.reference2, &p.source, &p.instrument})
    if (*o) nouns.push_back((*o)->noun);
  return nouns;
}

}  // namespace

std::string toString(SwapGroup group) {
  switch (group) {
    case SwapGroup::kKeyNoun:
      return "key_noun";
    case SwapGroup::kKeyColor:
      return "key_color";
    case SwapGroup::kKeySize:
      return "key_size";
    case SwapGroup::kKeyMaterial:
      return "key_material";
    case SwapGroup::kRelation:
      return "relation";
  }
  return "key_noun";
}

std::optional<SwapGroup> swapGroupFromString(const std::string& name) {
  for (SwapGroup g : allSwapGroups())
    if (toString(g) == name) return g;
  return std::nullopt;
}

const std::vector<SwapGroup>& allSwapGroups() {
  static const std::vector<SwapGroup> groups = {SwapGroup::kKeyNoun, SwapGroup::kKeyColor,
                                                SwapGroup::kKeySize, SwapGroup::kKeyMaterial,
                                                SwapGroup::kRelation};
  return groups;
}

bool VocabularyEntry::operator<(const VocabularyEntry& o) const {
  return std::tie(canonical, words, plural) < std::tie(o.canonical, o.words, o.plural);
}

bool VocabularyEntry::operator==(const VocabularyEntry& o) const {
  return canonical == o.canonical && words == o.words && plural == o.plural;
}

bool Vocabulary::contains(SwapGroup group, const std::string& words) const {
  const auto it = entries.find(group);
  if (it == entries.end()) return false;
  for (const auto& e : it->second)
    if (e.words == words) return true;
  return false;
}

Vocabulary collectVocabulary(const std::vector<InstructionParse>& parses) {
  Vocabulary v;
  for (const auto& p : parses) {
    addObject(p, p.key, v);
    if (p.reference) addObject(p, *p.reference, v);
    if (p.reference2) addObject(p, *p.reference2, v);
    if (!p.relation_implied && !p.relation_span.empty() && p.relation != kTwoReferenceRelation)
      v.entries[SwapGroup::kRelation].push_back({p.relation, p.words(p.relation_span), false});
  }
  for (auto& [group, list] : v.entries) {
    (void)group;
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return v;
}

Expected<LanguageCounterexample, CounterexampleError> makeLanguageCounterexample(
    const InstructionParse& p, const Vocabulary& vocabulary, SwapGroup group, uint64_t seed) {
  const GroupValue original = groupValue(p, group);
  if (original.span.empty() || original.canonical.empty() || original.span.end > p.tokens.size()) {
    const std::string why = group == SwapGroup::kRelation && p.relation_implied
                                ? "the relation '" + p.relation + "' is implied, not worded"
                                : "the instruction names no " + toString(group);
    return CounterexampleError{CounterexampleErrorKind::kNoSuchGroup, why};
  }
  if (group == SwapGroup::kRelation && p.relation == kTwoReferenceRelation)
    return CounterexampleError{
        CounterexampleErrorKind::kNoAlternative,
        "'between' takes two references; no one-word-group swap keeps the sentence"};

  std::vector<VocabularyEntry> options;
  const auto it = vocabulary.entries.find(group);
  if (it != vocabulary.entries.end()) {
    const std::vector<std::string> others = otherNouns(p);
    for (const auto& e : it->second) {
      if (e.canonical == original.canonical) continue;
      if (group == SwapGroup::kKeyNoun &&
          (e.plural != p.key.plural ||
           std::find(others.begin(), others.end(), e.canonical) != others.end()))
        continue;
      options.push_back(e);
    }
  }
  if (options.empty())
    return CounterexampleError{
        CounterexampleErrorKind::kNoAlternative,
        "the vocabulary has no other " + toString(group) + " than '" + original.canonical + "'"};
  const VocabularyEntry& pick = options[mix(seed) % options.size()];

  LanguageCounterexample c;
  c.group = group;
  c.span = original.span;
  c.original_words = p.words(original.span);
  c.original_canonical = original.canonical;
  c.replacement_words = pick.words;
  c.replacement_canonical = pick.canonical;
  const Token& first = p.tokens[original.span.begin];
  const Token& last = p.tokens[original.span.end - 1];
  const size_t begin = first.offset, end = last.offset + last.length;
  c.instruction = p.instruction.substr(0, begin) + pick.words + p.instruction.substr(end);
  return c;
}

std::vector<SwapGroup> swappableGroups(const InstructionParse& parse,
                                       const Vocabulary& vocabulary) {
  std::vector<SwapGroup> groups;
  for (SwapGroup g : allSwapGroups())
    if (makeLanguageCounterexample(parse, vocabulary, g, 0).ok()) groups.push_back(g);
  return groups;
}

}  // namespace contrast
}  // namespace ftncfm
