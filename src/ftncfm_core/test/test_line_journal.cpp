// LineJournal: what a killed job's rerun keeps (issue 15).
#include "ftncfm_core/line_journal.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <vector>

#include "ftncfm_core/test_support/temp_dir.h"

namespace ftncfm {
namespace {

std::string contents(const std::string& path) {
  std::stringstream text;
  text << std::ifstream(path, std::ios::binary).rdbuf();
  return text.str();
}

std::vector<std::string> reopen(const std::string& path, const std::string& key,
                                bool* replaced = nullptr) {
  std::vector<std::string> lines;
  LineJournal journal("test journal", path, key, [&](const std::string& line) {
    lines.push_back(line);
    return true;
  });
  if (replaced) *replaced = journal.replacedOther();
  EXPECT_EQ(journal.restored(), lines.size());
  return lines;
}

TEST(LineJournal, ARerunWithTheSameKeyKeepsTheWholeLinesAndDropsATornOne) {
  test::TempDir dir("line_journal", test::TempDir::kPerTest);
  const std::string path = dir.file("sub/out.journal");
  {
    LineJournal journal("test journal", path, "key 1", [](const std::string&) { return true; });
    EXPECT_EQ(journal.restored(), 0u);
    journal.append("a");
    journal.append("b");
    EXPECT_EQ(journal.appended(), 2u);
  }
  std::ofstream(path, std::ios::app) << "c cut short by a ki";  // no newline: torn
  EXPECT_EQ(reopen(path, "key 1"), (std::vector<std::string>{"a", "b"}));
  // The torn tail is gone from the file, so the next line starts whole.
  EXPECT_EQ(contents(path), "key 1\na\nb\n");
  {
    LineJournal journal("test journal", path, "key 1", [](const std::string&) { return true; });
    journal.append("c");
  }
  EXPECT_EQ(reopen(path, "key 1"), (std::vector<std::string>{"a", "b", "c"}));
}

TEST(LineJournal, AnotherKeyStartsOverAndARejectedLineEndsWhatIsKept) {
  test::TempDir dir("line_journal", test::TempDir::kPerTest);
  const std::string path = dir.file("out.journal");
  std::ofstream(path) << "key 1\na\nbad\nc\n";
  bool replaced = false;
  EXPECT_TRUE(reopen(path, "key 2", &replaced).empty());
  EXPECT_TRUE(replaced);
  EXPECT_EQ(contents(path), "key 2\n");

  std::ofstream(path) << "key 1\na\nbad\nc\n";
  std::vector<std::string> taken;
  LineJournal journal("test journal", path, "key 1", [&](const std::string& line) {
    if (line == "bad") return false;
    taken.push_back(line);
    return true;
  });
  EXPECT_EQ(taken, std::vector<std::string>{"a"});
  EXPECT_FALSE(journal.replacedOther());
  journal.remove();
  EXPECT_FALSE(std::ifstream(path).good());
}

TEST(LineJournal, AJournalThatCannotBeWrittenNamesItself) {
  test::TempDir dir("line_journal", test::TempDir::kPerTest);
  std::ofstream(dir.file("a_file")) << "x";
  try {
    LineJournal journal("test journal", dir.file("a_file/out.journal"), "k",
                        [](const std::string&) { return true; });
    FAIL() << "no throw";
  } catch (const std::runtime_error& error) {
    EXPECT_NE(std::string(error.what())
                  .find("cannot write the test journal '" + dir.file("a_file/out.journal") + "'"),
              std::string::npos)
        << error.what();
  }
  LineJournal none("test journal", "", "k", [](const std::string&) { return true; });
  EXPECT_NO_THROW(none.append("x"));
  EXPECT_NO_THROW(none.remove());
}

}  // namespace
}  // namespace ftncfm
