// Issue 11 item 4: the swapped instruction differs from the original in exactly the swapped word
// group, and the new words come from the data set's own vocabulary.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "ftncfm_contrast/language_counterexample.h"
#include "ftncfm_contrast/parse_json.h"
#include "test_data.h"

namespace ftncfm {
namespace contrast {
namespace {

using nlohmann::json;

std::vector<InstructionParse> parseAll(const std::vector<std::string>& instructions) {
  std::vector<InstructionParse> parses;
  for (const auto& text : instructions) {
    const ParseResult r = testing::defaultParser().parse(text);
    if (!r.ok())
      ADD_FAILURE() << text << ": " << r.error().reason;
    else
      parses.push_back(r.value());
  }
  return parses;
}

std::vector<std::string> benchmarkInstructions() {
  const nlohmann::json doc = testing::loadParseCases();  // kept alive: the loop reads into it
  std::vector<std::string> out;
  for (const auto& c : doc["benchmark"]) out.push_back(c["instruction"]);
  return out;
}

std::vector<std::string> texts(const std::vector<Token>& tokens, size_t begin, size_t end) {
  std::vector<std::string> out;
  for (size_t i = begin; i < end && i < tokens.size(); ++i) out.push_back(tokens[i].text);
  return out;
}

// The parse fields a swap of `group` may change; everything else must survive a re-parse.
void expectOnlyGroupChanged(const InstructionParse& before, const InstructionParse& after,
                            SwapGroup group, const std::string& replacement) {
  json b = toJson(before), a = toJson(after);
  for (auto* j : {&b, &a}) {
    j->erase("instruction");
    j->erase("normalized");
    (*j)["key"].erase("words");
  }
  switch (group) {
    case SwapGroup::kKeyNoun:
      EXPECT_EQ(a["key"]["noun"], replacement);
      b["key"].erase("noun"), a["key"].erase("noun");
      break;
    case SwapGroup::kKeyColor:
      EXPECT_EQ(a["key"]["color"], replacement);
      b["key"].erase("color"), a["key"].erase("color");
      break;
    case SwapGroup::kKeySize:
      EXPECT_EQ(a["key"]["size"], replacement);
      b["key"].erase("size"), a["key"].erase("size");
      break;
    case SwapGroup::kKeyMaterial:
      EXPECT_EQ(a["key"]["material"], replacement);
      b["key"].erase("material"), a["key"].erase("material");
      break;
    case SwapGroup::kRelation:
      EXPECT_EQ(a["relation"], replacement);
      // The action may follow the relation by rule ("move X into Y" is a pick-and-place).
      for (auto* j : {&b, &a}) j->erase("relation"), j->erase("relation_words"), j->erase("action");
      break;
  }
  EXPECT_EQ(b.dump(), a.dump());
}

TEST(LanguageCounterexample, BenchmarkSwapsChangeExactlyOneGroupFromTheDataSetVocabulary) {
  const std::vector<InstructionParse> parses = parseAll(benchmarkInstructions());
  const Vocabulary vocabulary = collectVocabulary(parses);
  std::map<SwapGroup, size_t> made;
  for (const auto& p : parses) {
    for (SwapGroup group : allSwapGroups()) {
      for (uint64_t seed = 0; seed < 4; ++seed) {
        const auto r = makeLanguageCounterexample(p, vocabulary, group, seed);
        if (!r.ok()) {
          EXPECT_FALSE(r.error().reason.empty());
          continue;
        }
        const LanguageCounterexample& c = r.value();
        ++made[group];
        SCOPED_TRACE(p.instruction + " -> " + c.instruction);
        // Same words before and after the span, the replacement in between, nothing else.
        const auto tokens = tokenize(c.instruction);
        const auto replacement = tokenize(c.replacement_words);
        const size_t tail = p.tokens.size() - c.span.end;
        ASSERT_EQ(tokens.size(), c.span.begin + replacement.size() + tail);
        EXPECT_EQ(texts(tokens, 0, c.span.begin), texts(p.tokens, 0, c.span.begin));
        EXPECT_EQ(texts(tokens, c.span.begin, c.span.begin + replacement.size()),
                  texts(replacement, 0, replacement.size()));
        EXPECT_EQ(texts(tokens, tokens.size() - tail, tokens.size()),
                  texts(p.tokens, c.span.end, p.tokens.size()));
        EXPECT_NE(c.original_words, c.replacement_words);
        EXPECT_NE(c.original_canonical, c.replacement_canonical);
        EXPECT_TRUE(vocabulary.contains(group, c.replacement_words));
        // The text around the span is verbatim, byte for byte.
        const size_t begin = p.tokens[c.span.begin].offset;
        EXPECT_EQ(c.instruction.substr(0, begin), p.instruction.substr(0, begin));
        // And the parser reads the swapped group, and only it, differently.
        const ParseResult reparsed = testing::defaultParser().parse(c.instruction);
        ASSERT_TRUE(reparsed.ok()) << reparsed.error().reason;
        expectOnlyGroupChanged(p, reparsed.value(), group, c.replacement_canonical);
        // Deterministic in the seed.
        EXPECT_EQ(makeLanguageCounterexample(p, vocabulary, group, seed).value().instruction,
                  c.instruction);
      }
    }
  }
  EXPECT_GT(made[SwapGroup::kKeyNoun], 0u);
  EXPECT_GT(made[SwapGroup::kKeyColor], 0u);
  EXPECT_GT(made[SwapGroup::kRelation], 0u);
}

TEST(LanguageCounterexample, VocabularyHoldsOnlyWhatTheDataSetSays) {
  const Vocabulary v = collectVocabulary(
      parseAll({"put the red block in the bowl", "push the ball to the left of the plate"}));
  std::vector<std::string> nouns, colors, relations;
  for (const auto& e : v.entries.at(SwapGroup::kKeyNoun))
    nouns.push_back(e.canonical + "=" + e.words);
  for (const auto& e : v.entries.at(SwapGroup::kKeyColor)) colors.push_back(e.words);
  for (const auto& e : v.entries.at(SwapGroup::kRelation))
    relations.push_back(e.canonical + "=" + e.words);
  EXPECT_EQ(nouns,
            (std::vector<std::string>{"ball=ball", "bowl=bowl", "cube=block", "plate=plate"}));
  EXPECT_EQ(colors, (std::vector<std::string>{"red"}));
  EXPECT_EQ(relations, (std::vector<std::string>{"in=in", "left_of=to the left of"}));
  EXPECT_EQ(v.entries.count(SwapGroup::kKeySize), 0u);
}

TEST(LanguageCounterexample, KeepsEverythingElseVerbatim) {
  const auto parses =
      parseAll({"Please, put the RED block into the bowl!", "put the yellow ball in the bowl"});
  const Vocabulary v = collectVocabulary(parses);
  const auto color = makeLanguageCounterexample(parses[0], v, SwapGroup::kKeyColor, 7);
  ASSERT_TRUE(color.ok()) << color.error().reason;
  EXPECT_EQ(color.value().instruction, "Please, put the yellow block into the bowl!");
  const auto noun = makeLanguageCounterexample(parses[0], v, SwapGroup::kKeyNoun, 7);
  ASSERT_TRUE(noun.ok()) << noun.error().reason;
  EXPECT_EQ(noun.value().instruction,
            "Please, put the RED ball into the bowl!");  // not the bowl itself
}

TEST(LanguageCounterexample, ErrorsWhenTheGroupOrAnAlternativeIsMissing) {
  const auto parses = parseAll({"touch the red cube", "push the cube next to the plate",
                                "put the spoon between the cup and the plate"});
  const Vocabulary v = collectVocabulary(parses);
  const auto implied = makeLanguageCounterexample(parses[0], v, SwapGroup::kRelation, 0);
  ASSERT_FALSE(implied.ok());
  EXPECT_EQ(implied.error().kind, CounterexampleErrorKind::kNoSuchGroup);
  EXPECT_NE(implied.error().reason.find("implied"), std::string::npos);
  const auto no_color = makeLanguageCounterexample(parses[1], v, SwapGroup::kKeyColor, 0);
  ASSERT_FALSE(no_color.ok());
  EXPECT_EQ(no_color.error().kind, CounterexampleErrorKind::kNoSuchGroup);
  const auto one_color = makeLanguageCounterexample(parses[0], v, SwapGroup::kKeyColor, 0);
  ASSERT_FALSE(one_color.ok());  // red is the only color the data set names
  EXPECT_EQ(one_color.error().kind, CounterexampleErrorKind::kNoAlternative);
  const auto one_relation = makeLanguageCounterexample(parses[1], v, SwapGroup::kRelation, 0);
  ASSERT_FALSE(one_relation.ok());  // "between" is not a one-group swap, so next_to has no rival
  EXPECT_EQ(one_relation.error().kind, CounterexampleErrorKind::kNoAlternative);
  EXPECT_FALSE(makeLanguageCounterexample(parses[2], v, SwapGroup::kRelation, 0).ok());
  EXPECT_EQ(swappableGroups(parses[0], v), (std::vector<SwapGroup>{SwapGroup::kKeyNoun}));
}

TEST(LanguageCounterexample, SeedsReachDifferentAlternatives) {
  const auto parses = parseAll(benchmarkInstructions());
  const Vocabulary v = collectVocabulary(parses);
  std::set<std::string> seen;
  for (uint64_t seed = 0; seed < 64; ++seed)
    seen.insert(makeLanguageCounterexample(parses[0], v, SwapGroup::kKeyColor, seed)
                    .value()
                    .replacement_words);
  EXPECT_GE(seen.size(), 3u);  // yellow, green, purple, blue, orange: several reached
}

TEST(LanguageCounterexample, GroupNamesRoundTrip) {
  for (SwapGroup g : allSwapGroups()) EXPECT_EQ(swapGroupFromString(toString(g)), g);
  EXPECT_FALSE(swapGroupFromString("verb"));
}

}  // namespace
}  // namespace contrast
}  // namespace ftncfm
