// The ftncfm_influence command and the option table it shares with the coordinator.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ftncfm_core/test_support/file_bytes.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_influence/influence_options.h"
#include "ftncfm_influence/influence_results.h"
#include "influence_test_data.h"

namespace ftncfm::influence {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int status = -1;  // the exit status; 128 + N when signal N ended it
  std::string output;
};

using ftncfm::test::fileBytes;

// What two runs of the same job must share: everything but the seconds.
void expectSameResults(const InfluenceResults& a, const InfluenceResults& b) {
  EXPECT_EQ(a.dataset_id, b.dataset_id);
  EXPECT_EQ(a.model_id, b.model_id);
  ASSERT_EQ(a.records.size(), b.records.size());
  for (size_t i = 0; i < a.records.size(); ++i) {
    EXPECT_EQ(a.records[i].id.str(), b.records[i].id.str()) << i;
    EXPECT_EQ(a.records[i].base_score, b.records[i].base_score) << i;  // bit for bit
    EXPECT_EQ(a.records[i].elite, b.records[i].elite) << i;
    EXPECT_EQ(a.records[i].worker_id, b.records[i].worker_id) << i;
  }
  ASSERT_EQ(a.shards.size(), b.shards.size());
  for (size_t i = 0; i < a.shards.size(); ++i) {
    EXPECT_EQ(a.shards[i].attempts, b.shards[i].attempts) << i;
    EXPECT_EQ(a.shards[i].scored_by, b.shards[i].scored_by) << i;
  }
  ASSERT_EQ(a.tasks.size(), b.tasks.size());
  for (size_t t = 0; t < a.tasks.size(); ++t) {
    EXPECT_EQ(a.tasks[t].scale, b.tasks[t].scale);
    EXPECT_EQ(a.tasks[t].final_residual, b.tasks[t].final_residual);
  }
}

class InfluenceCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new test::TempDir("influence_cli");
    files_ = test::writeModelFixture(dir_->str());
  }
  static void TearDownTestSuite() { delete dir_; }

  // `prefix` goes before the command (prlimit ...).
  static CliRun run(const std::string& arguments, const std::string& prefix = "") {
    const std::string log = dir_->file("cli.log");
    const std::string command =
        prefix + std::string(INFLUENCE_CLI) + " " + arguments + " > " + log + " 2>&1";
    CliRun r;
    const int raw = std::system(command.c_str());
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : WIFSIGNALED(raw) ? 128 + WTERMSIG(raw) : -1;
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
    const std::string value = name == "lissa/hessian"            ? "gauss_newton"
                              : name == "lissa/gauss_newton_jvp" ? "forward_difference"
                              : name == "scoring_method"         ? "exact"
                              : name == "batch_tasks"            ? "false"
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
  InfluenceJobParams jvp;
  setInfluenceOption(jvp, "lissa/gauss_newton_jvp", {"central_difference"});
  EXPECT_EQ(jvp.lissa.gauss_newton_jvp, GaussNewtonJvp::kCentralDifference);
  EXPECT_THROW(setInfluenceOption(jvp, "lissa/gauss_newton_jvp", {"reverse"}),
               std::invalid_argument);
  setInfluenceOption(jvp, "lissa/jvp_relative_step", {"0"});
  EXPECT_THROW(jvp.validateOptions(), std::invalid_argument);
}

TEST_F(InfluenceCliTest, WritesTheLibrarysResultsBitForBit) {
  const std::string out = dir_->file("influence.json");
  const CliRun r =
      run("--data " + files_.dataset_path + " --model " + files_.model_path + " --out " + out +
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
  const std::string common = "--data " + files_.dataset_path + " --model " + files_.model_path +
                             " --out " + dir_->file("bad/influence.json");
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
  // Missing inputs exit 2 before loading anything (they exited 1 after the guide was loaded).
  const CliRun nofile = run("--data /nonexistent.ftds --model " + files_.model_path + " --out " +
                            dir_->file("x.json"));
  EXPECT_EQ(nofile.status, 2) << nofile.output;
  EXPECT_NE(nofile.output.find("--data '/nonexistent.ftds' does not exist or is not a file"),
            std::string::npos)
      << nofile.output;
}

// Issue 15: an output that cannot be written is refused at start, before the s_val solve and the
// scoring (it failed after them). A FIFO stands for /dev/full (not a regular file: the rename
// would replace it) without risking the device if the check ever broke.
TEST_F(InfluenceCliTest, AnOutputThatCannotBeWrittenIsRefusedBeforeAnyWork) {
  std::ofstream(dir_->file("a_file")) << "x";
  ASSERT_EQ(::mkfifo(dir_->file("a_fifo").c_str(), 0644), 0);
  fs::create_directories(dir_->file("journal_is_a_folder.json.journal"));
  const std::string inputs = "--data " + files_.dataset_path + " --model " + files_.model_path;
  const std::vector<std::pair<std::string, std::string>> bad = {
      {dir_->file("a_file/sub/influence.json"),
       "--out '" + dir_->file("a_file/sub/influence.json") + "' cannot be written (" +
           dir_->file("a_file") + " is not a folder)"},
      {dir_->str(), "--out '" + dir_->str() + "' cannot be written (it is a folder)"},
      {dir_->file("a_fifo"),
       "--out '" + dir_->file("a_fifo") + "' cannot be written (not a regular file)"},
      {dir_->file("journal_is_a_folder.json"), "--out's journal '" +
                                                   dir_->file("journal_is_a_folder.json.journal") +
                                                   "' cannot be written (it is a folder)"},
  };
  for (const auto& [out, reason] : bad) {
    SCOPED_TRACE(out);
    const CliRun r = run(inputs + " --out " + out);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(reason), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("[influence] load"), std::string::npos) << r.output;
  }
}

// Past the file-size limit (SIGXFSZ ignored: the signal ended the run without a word) the command
// names the file, exit 1; the previous results stay byte for byte, no temporary is left, and the
// journal stays, so the same command with room again resumes every shard from it.
TEST_F(InfluenceCliTest, AFullDiskLeavesThePreviousResultsWhole) {
  const std::string out = dir_->file("full/influence.json");
  const std::string args = "--data " + files_.dataset_path + " --model " + files_.model_path +
                           " --out " + out +
                           " --depth 8 --minibatch-size 8 --chunk-size 4 --chunks-per-shard 2";
  ASSERT_EQ(run(args + " --seed 1").status, 0);
  const std::string previous = fileBytes(out);
  const std::string limit = std::to_string(previous.size() / 2);
  const CliRun full = run(args + " --seed 2", "prlimit --fsize=" + limit + " ");
  EXPECT_EQ(full.status, 1) << full.output;
  EXPECT_NE(full.output.find("ftncfm_influence: cannot write '" + out + "': File too large"),
            std::string::npos)
      << full.output;
  EXPECT_EQ(fileBytes(out), previous);
  for (const auto& entry : fs::directory_iterator(dir_->file("full"))) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
  ASSERT_TRUE(fs::exists(out + ".journal"));
  const CliRun again = run(args + " --seed 2");
  ASSERT_EQ(again.status, 0) << again.output;
  EXPECT_NE(again.output.find("[influence] resuming: 6 of 6 shards"), std::string::npos)
      << again.output;
  EXPECT_FALSE(fs::exists(out + ".journal"));
}

// Issue 15: SIGKILL while scoring, then the same command: the journalled shards are kept, the
// rest scored, and the results are an uninterrupted run's (scores bit for bit, the shard log).
// A journal of other settings is not used.
TEST_F(InfluenceCliTest, KilledWhileScoringTheSameCommandResumesToTheSameResults) {
  const std::string inputs = "--data " + files_.dataset_path + " --model " + files_.model_path +
                             " --depth 8 --minibatch-size 8 --seed 11 --chunk-size 4"
                             " --chunks-per-shard 1";
  const std::string whole = dir_->file("whole/influence.json");
  ASSERT_EQ(run(inputs + " --out " + whole).status, 0);

  const std::string out = dir_->file("killed/influence.json");
  const CliRun killed = run(inputs + " --out " + out + " --die-after-shards 3");
  EXPECT_EQ(killed.status, 128 + SIGKILL) << killed.output;
  EXPECT_FALSE(fs::exists(out));
  ASSERT_TRUE(fs::exists(out + ".journal"));

  const CliRun resumed = run(inputs + " --out " + out);
  ASSERT_EQ(resumed.status, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("[influence] resuming: 3 of 10 shards from " + out + ".journal"),
            std::string::npos)
      << resumed.output;
  EXPECT_FALSE(fs::exists(out + ".journal"));
  expectSameResults(readInfluenceResults(out), readInfluenceResults(whole));

  const std::string other = dir_->file("other/influence.json");
  ASSERT_EQ(run(inputs + " --out " + other + " --die-after-shards 2").status, 128 + SIGKILL);
  const CliRun reseeded = run(inputs + " --out " + other + " --seed 12");
  ASSERT_EQ(reseeded.status, 0) << reseeded.output;
  EXPECT_NE(reseeded.output.find("was written for other inputs or settings: replaced"),
            std::string::npos)
      << reseeded.output;
  EXPECT_EQ(reseeded.output.find("resuming"), std::string::npos) << reseeded.output;
}

}  // namespace
}  // namespace ftncfm::influence
