// Acceptance of issue 11 item 1: every committed case parses as expected, the benchmark exactly,
// unparseable input gets a reason and never a crash.
#include <gtest/gtest.h>

#include <random>
#include <set>

#include "ftncfm_contrast/parse_json.h"
#include "ftncfm_contrast/scene_match.h"
#include "test_data.h"

namespace ftncfm {
namespace contrast {
namespace {

using nlohmann::json;
using testing::defaultParser;
using testing::loadParseCases;

// Every field of the expected object, with the defaults the cases file leaves out.
std::string compareObject(const json& want, const ObjectPhrase& got, const std::string& role) {
  std::string diff;
  auto field = [&](const char* name, const std::string& value) {
    const std::string w = want.value(name, std::string());
    if (w != value) diff += role + "." + name + ": want '" + w + "', got '" + value + "'; ";
  };
  field("noun", got.noun);
  field("color", got.color);
  field("size", got.size);
  field("material", got.material);
  field("position", got.position);
  field("part", got.part);
  const auto modifiers = want.value("modifiers", std::vector<std::string>());
  if (modifiers != got.modifiers) diff += role + ".modifiers differ; ";
  if (want.value("plural", false) != got.plural) diff += role + ".plural differs; ";
  return diff;
}

std::string compareOptional(const json& expect, const char* role,
                            const std::optional<ObjectPhrase>& got) {
  if (!expect.contains(role))
    return got ? std::string(role) + ": want none, got '" + got->noun + "'; " : "";
  if (!got)
    return std::string(role) + ": want '" + expect[role].value("noun", "") + "', got none; ";
  return compareObject(expect[role], *got, role);
}

std::string spanWords(const InstructionParse& p, const std::string& name) {
  if (name == "verb") {
    std::string s;
    for (const auto& v : p.verb_spans) s += (s.empty() ? "" : "|") + p.words(v);
    return s;
  }
  if (name == "relation") return p.words(p.relation_span);
  const bool ref2 = name.rfind("reference2", 0) == 0;
  const bool ref = !ref2 && name.rfind("reference", 0) == 0;
  const ObjectPhrase* o = ref2  ? (p.reference2 ? &*p.reference2 : nullptr)
                          : ref ? (p.reference ? &*p.reference : nullptr)
                                : &p.key;
  if (!o) return "<none>";
  const std::string field =
      name.substr(name.find('_') == std::string::npos ? name.size() : name.find('_') + 1);
  if (field.empty() || field == name) return p.words(o->span);
  if (field == "noun") return p.words(o->noun_span);
  if (field == "color") return p.words(o->color_span);
  if (field == "size") return p.words(o->size_span);
  if (field == "material") return p.words(o->material_span);
  if (field == "position") return p.words(o->position_span);
  if (field == "part") return p.words(o->part_span);
  return "<unknown span " + name + ">";
}

// "" when the parse is exactly what the case expects.
std::string compareCase(const json& c, const ParseResult& r) {
  if (c.contains("error")) {
    if (r.ok())
      return "want error " + c["error"].get<std::string>() + ", got " + toJson(r.value()).dump();
    if (toString(r.error().kind) != c["error"])
      return "want error " + c["error"].get<std::string>() + ", got " + toJson(r.error()).dump();
    if (r.error().reason.empty()) return "error without a reason";
    return "";
  }
  if (!r.ok()) return "want a parse, got " + toJson(r.error()).dump();
  const InstructionParse& p = r.value();
  const json& e = c["expect"];
  std::string diff;
  if (e["action"] != p.action)
    diff += "action: want " + e["action"].dump() + ", got '" + p.action + "'; ";
  if (e.value("relation", "") != p.relation)
    diff += "relation: want " + e.value("relation", "") + ", got '" + p.relation + "'; ";
  diff += compareObject(e["key"], p.key, "key");
  diff += compareOptional(e, "reference", p.reference);
  diff += compareOptional(e, "reference2", p.reference2);
  diff += compareOptional(e, "source", p.source);
  diff += compareOptional(e, "instrument", p.instrument);
  if (e.contains("words"))
    for (const auto& [name, want] : e["words"].items())
      if (spanWords(p, name) != want.get<std::string>())
        diff += "words of " + name + ": want '" + want.get<std::string>() + "', got '" +
                spanWords(p, name) + "'; ";
  return diff.empty() ? "" : diff + "parse: " + toJson(p).dump();
}

void expectSpansValid(const InstructionParse& p) {
  const size_t n = p.tokens.size();
  auto valid = [n](const Span& s) { return s.begin <= s.end && s.end <= n; };
  for (const auto& v : p.verb_spans) EXPECT_TRUE(valid(v) && !v.empty());
  EXPECT_TRUE(valid(p.relation_span));
  for (const ObjectPhrase* o :
       {&p.key, p.reference ? &*p.reference : nullptr, p.reference2 ? &*p.reference2 : nullptr}) {
    if (!o) continue;
    EXPECT_FALSE(o->noun.empty());
    EXPECT_FALSE(o->noun_span.empty());
    for (const Span* s : {&o->span, &o->noun_span, &o->color_span, &o->size_span, &o->material_span,
                          &o->position_span, &o->part_span}) {
      EXPECT_TRUE(valid(*s));
      if (!s->empty()) {
        EXPECT_TRUE(s->begin >= o->span.begin && s->end <= o->span.end);
      }
    }
  }
}

TEST(ParseCases, EveryCommittedCaseParsesAsExpected) {
  const json doc = loadParseCases();
  size_t checked = 0;
  for (const auto& c : doc["cases"]) {
    const std::string instruction = c["instruction"];
    const ParseResult r = defaultParser().parse(instruction);
    const std::string diff = compareCase(c, r);
    EXPECT_EQ(diff, "") << "instruction: \"" << instruction << "\"";
    if (r.ok()) expectSpansValid(r.value());
    ++checked;
  }
  EXPECT_GE(checked, 60u);
}

TEST(ParseCases, BenchmarkInstructionsParseExactlyAndMatchTheirSceneObjects) {
  const json doc = loadParseCases();
  std::vector<SceneObject> scene;
  for (const auto& o : doc["scene_objects"]) scene.push_back({o["name"], o["shape"], o["color"]});
  std::set<std::string> tasks;
  for (const auto& c : doc["benchmark"]) {
    const std::string instruction = c["instruction"];
    const ParseResult r = defaultParser().parse(instruction);
    ASSERT_EQ(compareCase(c, r), "") << "instruction: \"" << instruction << "\"";
    const InstructionParse& p = r.value();
    const auto key = matchSceneObject(p.key, scene, defaultParser().lexicon());
    ASSERT_TRUE(key.ok()) << instruction << ": " << key.error();
    EXPECT_EQ(scene[key.value()].name, c["scene_key"]) << instruction;
    if (c.contains("scene_reference")) {
      ASSERT_TRUE(p.reference) << instruction;
      const auto ref = matchSceneObject(*p.reference, scene, defaultParser().lexicon());
      ASSERT_TRUE(ref.ok()) << instruction << ": " << ref.error();
      EXPECT_EQ(scene[ref.value()].name, c["scene_reference"]) << instruction;
    } else {
      EXPECT_FALSE(p.reference) << instruction;
    }
    expectSpansValid(p);
    tasks.insert(c["task"].get<std::string>());
  }
  EXPECT_EQ(tasks.size(), 9u);
  EXPECT_EQ(doc["benchmark"].size(), 33u);  // 3 reach x 4 + 3 push x 3 + 3 pick-place x 4 phrasings
}

TEST(ParseCases, MostCasesComeFromNoBenchmarkTask) {
  const json doc = loadParseCases();
  std::set<std::string> benchmark;
  for (const auto& c : doc["benchmark"]) benchmark.insert(c["instruction"]);
  size_t foreign = 0, unparseable = 0;
  for (const auto& c : doc["cases"]) {
    foreign += benchmark.count(c["instruction"]) == 0;
    unparseable += c.contains("error");
  }
  EXPECT_GE(foreign, 60u);
  EXPECT_GE(unparseable, 10u);
}

// Phrasings added after the committed cases, in the same format.
TEST(Parser, LaterPhrasings) {
  const json cases = json::parse(R"([
    {"instruction": "place the yellow and white mug in the microwave",
     "expect": {"action": "pick_place", "key": {"noun": "cup", "color": "yellow and white"},
                "relation": "in", "reference": {"noun": "microwave"},
                "words": {"key_color": "yellow and white"}}},
    {"instruction": "slide the red cube 10 cm to the left of the plate",
     "expect": {"action": "push", "key": {"noun": "cube", "color": "red"}, "relation": "left_of",
                "reference": {"noun": "plate"}}},
    {"instruction": "would you mind putting the ball in the bowl",
     "expect": {"action": "pick_place", "key": {"noun": "ball"}, "relation": "in",
                "reference": {"noun": "bowl"}}},
    {"instruction": "I would like the cube to be on the plate",
     "expect": {"action": "pick_place", "key": {"noun": "cube"}, "relation": "on",
                "reference": {"noun": "plate"}}},
    {"instruction": "place the cup upside down on the tray",
     "expect": {"action": "pick_place", "key": {"noun": "cup"}, "relation": "on",
                "reference": {"noun": "tray"}}},
    {"instruction": "store the grasped block in the drawer",
     "expect": {"action": "pick_place", "key": {"noun": "cube", "modifiers": ["grasped"]},
                "relation": "in", "reference": {"noun": "drawer"}}},
    {"instruction": "put the right cube on the left plate",
     "expect": {"action": "pick_place", "key": {"noun": "cube", "position": "right"},
                "relation": "on", "reference": {"noun": "plate", "position": "left"}}},
    {"instruction": "move the pot of soup onto the stove",
     "expect": {"action": "pick_place", "key": {"noun": "pot of soup"}, "relation": "on",
                "reference": {"noun": "stove"}}},
    {"instruction": "put the spoon in between the bowl and the cup",
     "expect": {"action": "pick_place", "key": {"noun": "spoon"}, "relation": "between",
                "reference": {"noun": "bowl"}, "reference2": {"noun": "cup"}}},
    {"instruction": "take the red block and rotate it left", "error": "missing_reference"},
    {"instruction": "move the block to the left", "error": "missing_reference"},
    {"instruction": "put the spoon between the cup then the plate", "error": "missing_reference"},
    {"instruction": "turn on the stove and put the moka pot on it",
     "error": "unresolved_pronoun"},
    {"instruction": "put the black bowl in the bottom drawer of the cabinet and close it",
     "error": "multiple_actions"}
  ])");
  for (const auto& c : cases) {
    const std::string instruction = c["instruction"];
    const ParseResult r = defaultParser().parse(instruction);
    EXPECT_EQ(compareCase(c, r), "") << "instruction: \"" << instruction << "\"";
  }
}

TEST(Parser, UnparseableInputGetsAReasonNotACrash) {
  const std::vector<std::pair<std::string, ParseErrorKind>> inputs = {
      {"", ParseErrorKind::kEmpty},
      {"\t\n  ", ParseErrorKind::kEmpty},
      {"...", ParseErrorKind::kEmpty},
      {"\xff\xfe\x80", ParseErrorKind::kEmpty},
      {"hello there", ParseErrorKind::kNoAction},
      {"the the the", ParseErrorKind::kNoObject},
      {"to the left of", ParseErrorKind::kMissingReference},
      {"between", ParseErrorKind::kMissingReference},
      {"it", ParseErrorKind::kNoObject},
      {"push it", ParseErrorKind::kUnresolvedPronoun},
      {"and and and", ParseErrorKind::kNoObject},
      {"of of of the", ParseErrorKind::kNoObject},
      {std::string(InstructionParser::kMaxInstructionBytes + 1, 'a'), ParseErrorKind::kTooLong},
  };
  for (const auto& [text, kind] : inputs) {
    const ParseResult r = defaultParser().parse(text);
    ASSERT_FALSE(r.ok()) << "\"" << text.substr(0, 40) << "\" parsed: " << toJson(r.value()).dump();
    EXPECT_EQ(toString(r.error().kind), toString(kind))
        << text.substr(0, 40) << ": " << r.error().reason;
    EXPECT_FALSE(r.error().reason.empty());
  }
}

TEST(Parser, MissingReferenceNamesTheRelation) {
  const ParseResult r = defaultParser().parse("left of");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error().reason, "relation 'left of' has no reference object");
}

// Bounded, seeded: random bytes, and random sequences of lexicon words and garbage, which reach
// far more grammar paths than bytes alone. Any outcome is fine except a crash, an exception, an
// internal error or an inconsistent parse.
TEST(Parser, RandomInputNeverCrashes) {
  std::mt19937_64 rng(20240611);
  const std::vector<std::string> words = {"the",
                                          "a",
                                          "put",
                                          "pick",
                                          "up",
                                          "and",
                                          "it",
                                          "in",
                                          "on",
                                          "to",
                                          "the left of",
                                          "between",
                                          "red",
                                          "small",
                                          "wooden",
                                          "block",
                                          "cube",
                                          "bowl",
                                          "of",
                                          "drawer",
                                          "top",
                                          "by pushing",
                                          "please",
                                          "could you",
                                          "gripper",
                                          "move",
                                          "from",
                                          "with",
                                          "that",
                                          "one",
                                          "zorb",
                                          ",",
                                          "'s",
                                          "?",
                                          "open",
                                          "first",
                                          "back",
                                          "then",
                                          "next to",
                                          "both",
                                          "glasses",
                                          "",
                                          "\xe2\x80\x99s",
                                          "-",
                                          "xqz"};
  size_t ok = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string text;
    if (i % 2 == 0) {
      const size_t n = rng() % 64;
      for (size_t k = 0; k < n; ++k) text.push_back(static_cast<char>(rng() % 256));
    } else {
      const size_t n = rng() % 14;
      for (size_t k = 0; k < n; ++k) text += words[rng() % words.size()] + (rng() % 3 ? " " : "");
    }
    const ParseResult r = defaultParser().parse(text);
    if (r.ok()) {
      ++ok;
      expectSpansValid(r.value());
      EXPECT_FALSE(r.value().action.empty()) << text;
    } else {
      EXPECT_NE(r.error().kind, ParseErrorKind::kInternal) << text << ": " << r.error().reason;
      EXPECT_FALSE(r.error().reason.empty()) << text;
    }
  }
  EXPECT_GT(ok, 0u);  // the word salad does reach successful parses
}

TEST(Parser, KeepsTheOriginalTextAndNormalizedTokens) {
  const ParseResult r = defaultParser().parse("Could you PUT the Red-Cube, into the bowl?");
  ASSERT_TRUE(r.ok()) << r.error().reason;
  EXPECT_EQ(r.value().instruction, "Could you PUT the Red-Cube, into the bowl?");
  EXPECT_EQ(r.value().normalized(), "could you put the red cube into the bowl");
  EXPECT_EQ(r.value().key.color, "red");
  EXPECT_EQ(r.value().relation, "in");
}

TEST(Tokenizer, LowerCasesSplitsAndRemembersOffsets) {
  const auto t = tokenize("Put the cabinet's Top-drawer, don't  \xc3\xa9 go!");
  std::vector<std::string> texts;
  for (const auto& k : t) texts.push_back(k.text);
  EXPECT_EQ(texts,
            (std::vector<std::string>{"put", "the", "cabinet", "top", "drawer", "dont", "go"}));
  EXPECT_TRUE(t[2].possessive);
  EXPECT_EQ(t[2].offset, 8u);
  EXPECT_EQ(t[2].length, 7u);  // "cabinet", the 's is not part of it
  EXPECT_EQ(t[5].length, 5u);  // "don't"
  EXPECT_TRUE(t[5].break_before);
  EXPECT_FALSE(t[4].break_before);
  const auto lets = tokenize("let's push it");
  EXPECT_EQ(lets[0].text, "lets");
  EXPECT_FALSE(lets[0].possessive);
}

}  // namespace
}  // namespace contrast
}  // namespace ftncfm
