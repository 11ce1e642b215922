// The ftncfm_influence command and the option table it shares with the coordinator.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_influence/influence_options.h"
#include "ftncfm_influence/influence_results.h"
#include "influence_test_data.h"

namespace ftncfm::influence {
namespace {

struct CliRun {
  int status = -1;
  std::string output;
};

class InfluenceCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("influence_cli");
    files_ = test::writeModelFixture(dir_->str());
  }
  static void TearDownTestSuite() { delete dir_; }

  static CliRun run(const std::string& arguments) {
    const std::string log = dir_->file("cli.log");
    const std::string command = std::string(INFLUENCE_CLI) + " " + arguments + " > " + log + " 2>&1";
    CliRun r;
    const int raw = std::system(command.c_str());
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::stringstream text;
    text << std::ifstream(log).rdbuf();
    r.output = text.str();
    return r;
  }

  static test::TempDir* dir_;
  static test::ModelFixtureFiles files_;
};

test::TempDir* InfluenceCliTest::dir_ = nullptr;
test::ModelFixtureFiles InfluenceCliTest::files_;

TEST(InfluenceOptions, EveryNameSetsItsFieldAndBadValuesNameTheOption) {
  InfluenceJobParams p;
  setInfluenceOption(p, "lissa/depth", {"12"});
  setInfluenceOption(p, "lissa/hessian", {"exact"});
  setInfluenceOption(p, "lissa/seed", {"7"});
  setInfluenceOption(p, "chunk_size", {"16"});
  setInfluenceOption(p, "elite_fraction", {"0.1"});
  setInfluenceOption(p, "tasks", {"a", "b"});
  setInfluenceOption(p, "batch_tasks", {"false"});
  setInfluenceOption(p, "scoring_method", {"central_difference"});
  setInfluenceOption(p, "central_difference_step", {"1e-3"});
  EXPECT_FALSE(p.batch_tasks);
  EXPECT_EQ(p.scoring_method, ScoringMethod::kCentralDifference);
  EXPECT_DOUBLE_EQ(p.central_difference_step, 1e-3);
  EXPECT_EQ(p.lissa.depth, 12);
  EXPECT_EQ(p.lissa.hessian, HessianKind::kExact);
  EXPECT_EQ(p.lissa.seed, 7u);
  EXPECT_EQ(p.chunk_size, 16u);
  EXPECT_DOUBLE_EQ(p.elite_fraction, 0.1);
  EXPECT_EQ(p.tasks, (std::vector<std::string>{"a", "b"}));
  for (const std::string& name : influenceOptionNames()) {
    InfluenceJobParams scratch;
    const std::string value = name == "lissa/hessian"    ? "gauss_newton"
                              : name == "scoring_method" ? "forward"
                              : name == "batch_tasks"    ? "false"
                                                         : "1";
    EXPECT_NO_THROW(setInfluenceOption(scratch, name, {value})) << name;
  }
  try {
    setInfluenceOption(p, "lissa/depth", {"deep"});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("lissa/depth: bad value 'deep'"), std::string::npos)
        << error.what();
  }
  EXPECT_THROW(setInfluenceOption(p, "no_such", {"1"}), std::invalid_argument);
  setInfluenceOption(p, "elite_fraction", {"1.5"});
  EXPECT_THROW(p.validateOptions(), std::invalid_argument);
}

TEST_F(InfluenceCliTest, WritesTheLibrarysResultsBitForBit) {
  const std::string out = dir_->file("influence.json");
  const CliRun r = run("--data " + files_.dataset_path + " --model " + files_.model_path +
                       " --out " + out +
                       " --depth 8 --minibatch-size 8 --power-iterations 5 --power-batch-size 16"
                       " --seed 11 --chunk-size 4 --chunks-per-shard 2");
  ASSERT_EQ(r.status, 0) << r.output;
  EXPECT_NE(r.output.find("[influence] scoring"), std::string::npos) << r.output;
  const InfluenceResults cli = readInfluenceResults(out);

  InfluenceScoringJob job(test::tinyJobParams(files_), {}, CancelToken());
  job.scoreAllLocally("library", CancelToken());
  const InfluenceResults library = job.results(0.0);
  ASSERT_EQ(cli.records.size(), library.records.size());
  for (size_t i = 0; i < cli.records.size(); ++i) {
    EXPECT_EQ(cli.records[i].id.str(), library.records[i].id.str());
    EXPECT_EQ(cli.records[i].base_score, library.records[i].base_score) << i;
    EXPECT_EQ(cli.records[i].elite, library.records[i].elite) << i;
  }
}

TEST_F(InfluenceCliTest, BadArgumentsExitTwoWithTheReasonBeforeAnyWork) {
  const std::string common =
      "--data " + files_.dataset_path + " --model " + files_.model_path + " --out " +
      dir_->file("bad/influence.json");
  const std::vector<std::pair<std::string, std::string>> bad = {
      {" --depth 0", "lissa depth must be positive"},
      {" --depth many", "--depth: bad value 'many'"},
      {" --elite-fraction 2", "elite_fraction must be in (0, 1]"},
      {" --hessian newton", "--hessian: bad value 'newton'"},
      {" --frobnicate 1", "unknown option '--frobnicate'"},
  };
  for (const auto& [arguments, reason] : bad) {
    SCOPED_TRACE(arguments);
    const CliRun r = run(common + arguments);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(reason), std::string::npos) << r.output;
  }
  const CliRun missing = run("--data " + files_.dataset_path + " --model " + files_.model_path);
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.output.find("--out is required"), std::string::npos) << missing.output;
  const CliRun help = run("--help");
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("usage: ftncfm_influence"), std::string::npos);
  const CliRun nofile = run("--data /nonexistent.ftds --model " + files_.model_path + " --out " +
                            dir_->file("x.json"));
  EXPECT_EQ(nofile.status, 1) << nofile.output;
  EXPECT_NE(nofile.output.find("/nonexistent.ftds"), std::string::npos) << nofile.output;
}

}  // namespace
}  // namespace ftncfm::influence
