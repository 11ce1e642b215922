// The vocabulary is data: a new synonym, color, relation or verb in a file changes the parse, and
// a malformed file fails loudly with its name and section.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "test_data.h"

namespace ftncfm {
namespace contrast {
namespace {

namespace fs = std::filesystem;

class TempDir {
 public:
  TempDir() {
    std::string pattern = (fs::temp_directory_path() / "ftncfm_lexicon_XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw std::runtime_error("mkdtemp failed");
    path_ = pattern;
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p) << text;
    return p.string();
  }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

InstructionParse parseOrFail(const InstructionParser& parser, const std::string& text) {
  const ParseResult r = parser.parse(text);
  if (!r.ok()) ADD_FAILURE() << text << ": " << r.error().reason;
  return r.ok() ? r.value() : InstructionParse{};
}

TEST(Lexicon, LoadsTheDefaultDataFiles) {
  const Lexicon lexicon = Lexicon::load(defaultDataDir());
  EXPECT_EQ(lexicon.canonicalNoun("block"), "cube");
  EXPECT_EQ(lexicon.color("grey"), "gray");
  EXPECT_EQ(lexicon.relation("to the left of"), "left_of");
  ASSERT_NE(lexicon.verb("pick up"), nullptr);
  EXPECT_EQ(lexicon.verb("pick up")->action, "pick");
  EXPECT_EQ(lexicon.singular("boxes"), std::make_pair(std::string("box"), true));
  EXPECT_EQ(lexicon.singular("glass"), std::make_pair(std::string("glass"), false));
  EXPECT_EQ(lexicon.singular("knives"), std::make_pair(std::string("knife"), true));
  EXPECT_GE(lexicon.maxPhraseTokens(), 5u);  // "on the left side of"
}

TEST(Lexicon, ANewSynonymInAUserFileChangesTheParse) {
  const InstructionParser before(Lexicon::load(defaultDataDir()));
  EXPECT_EQ(parseOrFail(before, "push the gizmo").key.noun, "gizmo");

  TempDir dir;
  Lexicon lexicon = Lexicon::load(defaultDataDir());
  lexicon.mergeFile(
      dir.write("user.json", R"({"synonyms": {"gizmo": "cube", "Widget-Box": "box"}})"));
  const InstructionParser after(std::move(lexicon));
  EXPECT_EQ(parseOrFail(after, "push the gizmo").key.noun, "cube");
  EXPECT_EQ(parseOrFail(after, "push the gizmos").key.noun, "cube");
  EXPECT_TRUE(parseOrFail(after, "push the gizmos").key.plural);
  EXPECT_EQ(parseOrFail(after, "put the cube in the widget box").reference->noun, "box");
}

TEST(Lexicon, AnEditedDataDirectoryChangesTheParse) {
  TempDir dir;
  for (const auto& name : Lexicon::dataFileNames())
    fs::copy_file(fs::path(defaultDataDir()) / name, dir.path() / name);
  std::ifstream in(dir.path() / "nouns.json");
  nlohmann::json nouns = nlohmann::json::parse(in);
  in.close();
  nouns["synonyms"]["block"] = "brick";  // a user for whom a block is a brick, not a cube
  dir.write("nouns.json", nouns.dump());
  const InstructionParser parser(Lexicon::load(dir.path().string()));
  EXPECT_EQ(parseOrFail(parser, "stack the red block on the tray").key.noun, "brick");
  EXPECT_EQ(parseOrFail(testing::defaultParser(), "stack the red block on the tray").key.noun,
            "cube");
}

TEST(Lexicon, NewColorsRelationsAndVerbsComeFromData) {
  const std::string extra = R"({
    "colors": {"chartreuse": "chartreuse"},
    "relations": {"to the north of": "behind"},
    "verbs": {"yeet": {"action": "throw"}},
    "filler": ["pretty please"]
  })";
  EXPECT_EQ(parseOrFail(testing::defaultParser(), "push the chartreuse cube").key.color, "");
  Lexicon lexicon = Lexicon::load(defaultDataDir());
  lexicon.mergeJsonText(extra, "inline");
  const InstructionParser parser(std::move(lexicon));
  const InstructionParse p =
      parseOrFail(parser, "pretty please yeet the chartreuse cube to the north of the box");
  EXPECT_EQ(p.action, "throw");
  EXPECT_EQ(p.key.color, "chartreuse");
  EXPECT_EQ(p.relation, "behind");
  EXPECT_EQ(p.words(p.relation_span), "to the north of");
}

TEST(Lexicon, MalformedFilesFailWithTheirNameAndSection) {
  TempDir dir;
  auto message = [&](const std::string& text) {
    Lexicon lexicon;
    try {
      lexicon.mergeFile(dir.write("bad.json", text));
    } catch (const LexiconError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{not json").find("not valid JSON"), std::string::npos);
  EXPECT_NE(message("[1, 2]").find("top level"), std::string::npos);
  EXPECT_NE(message(R"({"colours": {}})").find("unknown section"), std::string::npos);
  EXPECT_NE(message(R"({"colors": 3})").find("section 'colors'"), std::string::npos);
  EXPECT_NE(message(R"({"verbs": {"zap": {}}})").find("the action of 'zap'"), std::string::npos);
  EXPECT_NE(message(R"({"synonyms": {"!!": "cube"}})").find("has no words"), std::string::npos);
  EXPECT_NE(message(R"({"compound_actions": {"pick": "x"}})").find("first+then"),
            std::string::npos);
  EXPECT_NE(message(R"({"plural_suffix_rules": [["s"]]})").find("suffix"), std::string::npos);
  EXPECT_NE(message("{}").find("no error"), std::string::npos);
  try {
    Lexicon::load((dir.path() / "missing").string());
    ADD_FAILURE() << "loading a missing directory succeeded";
  } catch (const LexiconError& e) {
    EXPECT_NE(std::string(e.what()).find("verbs.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace contrast
}  // namespace ftncfm
