// The ftncfm_distill command on the tiny fixture: every --method writes the budgeted number of
// samples; --help and bad arguments do no work.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>

#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_distill/task_budgets.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "weights_fixture.h"

namespace ftncfm::distill {
namespace {

namespace fs = std::filesystem;

struct CliRun {
  int status = -1;
  std::string output;  // stdout and stderr
};

class DistillCliTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ftncfm::test::TempDir("distill_cli");
    files_ = ftncfm::test::writeModelFixture(dir_->str());
    const Dataset data = loadDatasetCache(files_.dataset_path);
    weights_ = dir_->file("influence.json");
    test::writeWeightsFile(weights_, data, datasetId(data), test::testScore);
    std::map<std::string, int64_t> counts;
    for (size_t i : data.train_indices) ++counts[data.samples[i].task];
    for (const auto& [task, count] : counts) {
      tasks_.push_back(task);
      counts_.push_back(count);
    }
  }
  static void TearDownTestSuite() { delete dir_; }

  static CliRun run(const std::string& arguments, const std::string& prefix = "") {
    const std::string log = dir_->file("cli.log");
    const std::string command =
        prefix + std::string(DISTILL_CLI) + " " + arguments + " > " + log + " 2>&1";
    CliRun result;
    const int raw = std::system(command.c_str());
    result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    result.output = text.str();
    return result;
  }

  static std::string common() {
    return "--dataset " + files_.dataset_path + " --guide " + files_.model_path +
           " --iterations 3 --frequencies 64 --threads 1 --seed 5";
  }

  static ftncfm::test::TempDir* dir_;
  static ftncfm::test::ModelFixtureFiles files_;
  static std::string weights_;
  static std::vector<std::string> tasks_;
  static std::vector<int64_t> counts_;
};

ftncfm::test::TempDir* DistillCliTest::dir_ = nullptr;
ftncfm::test::ModelFixtureFiles DistillCliTest::files_;
std::string DistillCliTest::weights_;
std::vector<std::string> DistillCliTest::tasks_;
std::vector<int64_t> DistillCliTest::counts_;

TEST_F(DistillCliTest, EveryMethodWritesTheBudgetedSampleCount) {
  const std::vector<int64_t> budgets = taskBudgets(counts_, 0.2);
  ASSERT_EQ(budgets, (std::vector<int64_t>{4, 3}));  // round(0.2 * 36) = 7, largest remainder
  for (const std::string method : {"ftncfm", "random", "topk", "uniform_ncfm", "random_weights"}) {
    SCOPED_TRACE(method);
    const std::string out = dir_->file("out_" + method);
    const CliRun r = run(common() + " --weights " + weights_ + " --method " + method +
                         " --ratio 0.2 --out " + out);
    ASSERT_EQ(r.status, 0) << r.output;
    EXPECT_NE(r.output.find("coreset " + method + ": 7 samples"), std::string::npos) << r.output;
    ASSERT_TRUE(fs::is_regular_file(out + "/coreset.bag"));
    std::ifstream in(out + "/manifest.json");
    const nlohmann::json manifest = nlohmann::json::parse(in);
    EXPECT_EQ(manifest.at("method"), method);
    EXPECT_EQ(manifest.at("budgets").get<std::vector<int64_t>>(), budgets);
    EXPECT_EQ(manifest.at("tasks").get<std::vector<std::string>>(), tasks_);
    ASSERT_EQ(manifest.at("sample_count"), 7);
    std::map<std::string, int64_t> per_task;
    for (const auto& sample : manifest.at("samples")) ++per_task[sample.at("task")];
    EXPECT_EQ(per_task[tasks_[0]], budgets[0]);
    EXPECT_EQ(per_task[tasks_[1]], budgets[1]);
    const bool ncfm = method.find("ncfm") != std::string::npos || method == "random_weights";
    EXPECT_EQ(manifest.at("status"), ncfm ? "iteration_cap" : "selection");
    if (ncfm) {
      EXPECT_EQ(manifest.at("iterations"), 3);
      EXPECT_NE(r.output.find("iteration 3/3"), std::string::npos) << r.output;
    }
  }
  // topk keeps each task's highest Score_base first.
  std::ifstream in(dir_->file("out_topk") + "/manifest.json");
  const nlohmann::json topk = nlohmann::json::parse(in);
  const auto& samples = topk.at("samples");
  EXPECT_GE(samples[0].at("weight").get<double>(), samples[1].at("weight").get<double>());
  // Uniform NCFM needs no weights file.
  const CliRun uniform =
      run(common() + " --method uniform_ncfm --ratio 0.2 --out " + dir_->file("out_plain"));
  EXPECT_EQ(uniform.status, 0) << uniform.output;
}

// SPEC.md's alternative weights-to-p mappings reach the draw and are recorded in the manifest.
TEST_F(DistillCliTest, TheProbabilityMappingIsUsedAndRecorded) {
  std::map<std::string, nlohmann::json> manifests;
  for (const std::string mapping : {"clip", "softmax"}) {
    const std::string out = dir_->file("mapping_" + mapping);
    const CliRun r = run(common() + " --weights " + weights_ +
                         " --method ftncfm --ratio 0.2 --iterations 1 --probability-mapping " +
                         mapping + " --temperature 0.5 --out " + out);
    ASSERT_EQ(r.status, 0) << r.output;
    std::ifstream in(out + "/manifest.json");
    manifests[mapping] = nlohmann::json::parse(in);
    EXPECT_EQ(manifests[mapping].at("weights").at("mapping"), mapping);
    EXPECT_EQ(manifests[mapping].at("weights").at("temperature"), 0.5);
  }
  // The same weights give other probabilities under softmax than under clip.
  bool differs = false;
  const auto& clip = manifests["clip"].at("samples");
  const auto& softmax = manifests["softmax"].at("samples");
  ASSERT_EQ(clip.size(), softmax.size());
  for (size_t i = 0; i < clip.size(); ++i) {
    differs = differs || clip[i].at("probability") != softmax[i].at("probability");
  }
  EXPECT_TRUE(differs);
}

// The product's promise in miniature: the coreset bag is data like any other. The project's own
// ingest command reads it at the model's size, and its own training command trains a policy on
// all of it, validating on the source data set's validation split.
TEST_F(DistillCliTest, ACoresetIngestsAndTrainsWithTheNormalCommands) {
  const std::string out = dir_->file("trainable");
  const CliRun distilled = run(common() + " --method uniform_ncfm --ratio 0.2 --out " + out);
  ASSERT_EQ(distilled.status, 0) << distilled.output;
  const Dataset source = loadDatasetCache(files_.dataset_path);
  auto join = [](const std::vector<std::string>& names) {
    std::string text;
    for (const std::string& name : names) text += (text.empty() ? "" : ",") + name;
    return text;
  };
  const std::string cache = out + "/coreset.ftncfmds";
  const std::string ingest = std::string(INGEST_CLI) + " -o " + cache +
                             " --segmentation markers --image_width 16 --image_height 16" +
                             " --joint_names " + join(source.state_names) + " --action_names " +
                             join(source.action_names) + " --action_rate_hz " +
                             std::to_string(source.control_rate_hz) + " " + out +
                             "/coreset.bag > " + dir_->file("ingest.log") + " 2>&1";
  ASSERT_EQ(std::system(ingest.c_str()), 0)
      << "ftncfm_ingest failed: see " << dir_->file("ingest.log");
  const Dataset coreset = loadDatasetCache(cache);
  ASSERT_EQ(coreset.samples.size(), 7u);

  const std::string policy = out + "/policy.ckpt", result = out + "/train.json";
  const std::string train = std::string(TRAIN_CLI) + " --data " + cache + " --validation-data " +
                            files_.dataset_path + " --out " + policy + " --result " + result +
                            " --image-size 16 --cnn-channels 8,16 --d-model 16 --heads 2" +
                            " --layers 1 --feedforward 32 --action-hidden 16" +
                            " --batch 4 --max-steps 20 --eval-every 5 --threads 1 > " +
                            dir_->file("train.log") + " 2>&1";
  ASSERT_EQ(std::system(train.c_str()), 0)
      << "ftncfm_train failed: see " << dir_->file("train.log");
  ASSERT_TRUE(fs::is_regular_file(policy));
  std::ifstream in(result);
  const nlohmann::json summary = nlohmann::json::parse(in);
  EXPECT_GT(summary.at("steps").get<int64_t>(), 0);
  EXPECT_EQ(summary.at("train_samples").get<int64_t>(), 7);  // every coreset sample, none held out
}

TEST_F(DistillCliTest, HelpAndBadArgumentsDoNoWork) {
  const std::string out = dir_->file("never");
  const CliRun help = run("--help --out " + out);
  EXPECT_EQ(help.status, 0);
  EXPECT_NE(help.output.find("usage: ftncfm_distill"), std::string::npos);
  const std::map<std::string, std::string> bad = {
      {" --method ftncfm --weights " + weights_ + " --ratio 0", "ratio must lie in (0, 1]"},
      {" --method ftncfm --weights " + weights_ + " --ratio 1.5", "ratio must lie in (0, 1]"},
      {" --method best --ratio 0.1", "unknown method 'best'"},
      {" --method topk --ratio 0.1", "needs a weights file"},
      {" --method ftncfm --weights /nonexistent/influence.json", "weights file '/nonexistent"},
      {" --method random --ratio abc", "--ratio: bad value 'abc' (not a number)"},
      {" --method random --frobnicate 1", "unknown option '--frobnicate'"},
      {" --method uniform_ncfm --ratio nan", "--ratio: bad value 'nan' (not a number)"},
      {" --method uniform_ncfm --iterations 0", "max_iterations must be positive"},
      {" --method uniform_ncfm --psi-lr inf", "--psi-lr: bad value 'inf' (not a number)"},
      {" --method uniform_ncfm --device tpu", "device 'tpu' is not a device"},
      {" --method random --probability-mapping exp", "unknown probability mapping 'exp'"},
      {" --method random --temperature 0", "temperature must be positive"},
  };
  for (const auto& [arguments, reason] : bad) {
    SCOPED_TRACE(arguments);
    const CliRun r = run(common() + arguments + " --out " + out);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(reason), std::string::npos) << r.output;
  }
  const CliRun missing = run("--dataset /nonexistent.ftncfmds --method random --out " + out);
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.output.find("data set '/nonexistent.ftncfmds' does not exist"),
            std::string::npos)
      << missing.output;
  EXPECT_FALSE(fs::exists(out)) << "a refused command made its output directory";
}

TEST_F(DistillCliTest, ProblemsFoundAfterLoadingFailBeforeTheWork) {
  // A data set whose states have no names cannot become a bag: refused before distilling.
  Dataset data = loadDatasetCache(files_.dataset_path);
  data.state_names.clear();
  const std::string unnamed = dir_->file("unnamed.ftncfmds");
  saveDatasetCache(data, unnamed);
  const CliRun r = run("--dataset " + unnamed + " --guide " + files_.model_path +
                       " --method uniform_ncfm --ratio 0.2 --out " + dir_->file("unnamed"));
  EXPECT_EQ(r.status, 1) << r.output;
  EXPECT_NE(r.output.find("2 state entries but 0 state names"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find("iteration"), std::string::npos) << r.output;
}

// Issue 15: weights of another data set, outputs that cannot be written (under a regular file, a
// file where the folder goes, a folder or a device where the checkpoint goes) and a file that is
// not what its option says are bad arguments: exit 2 at start, before anything is loaded.
TEST_F(DistillCliTest, ForeignWeightsAndUnwritableOutputsAreRefusedAtStart) {
  const Dataset data = loadDatasetCache(files_.dataset_path);
  const std::string foreign = dir_->file("foreign.json");
  test::writeWeightsFile(foreign, data, "0123456789abcdef", test::testScore);
  const std::string file = dir_->file("a_file");
  std::ofstream(file) << "x";
  const std::string ncfm = common() + " --method uniform_ncfm --ratio 0.2";
  const std::string out = " --out " + dir_->file("refused");
  const std::map<std::string, std::string> bad = {
      {common() + " --weights " + foreign + " --method ftncfm" + out,
       "was computed on data set 0123456789abcdef, not on " + datasetId(data)},
      {ncfm + " --out " + file + "/sub",
       "output directory '" + file + "/sub' cannot be written (" + file + " is not a folder)"},
      {ncfm + " --out " + file, "output directory '" + file + "' cannot be written (it is not a"},
      {ncfm + out + " --checkpoint " + dir_->str(), "checkpoint '" + dir_->str() + "' cannot be"},
      {ncfm + out + " --checkpoint " + file + "/ck", "checkpoint '" + file + "/ck' cannot be"},
      {ncfm + out + " --checkpoint /dev/full", "checkpoint '/dev/full' cannot be written (not a"},
      {"--dataset " + files_.dataset_path + " --method uniform_ncfm" + out,
       "guide checkpoint is not given"},
      {"--dataset " + files_.model_path + " --method random" + out, "not a data set cache"},
      {"--dataset " + files_.dataset_path + " --weights " + files_.model_path + " --method topk" +
           out,
       "weights file " + files_.model_path + " is not JSON"},
  };
  for (const auto& [arguments, reason] : bad) {
    SCOPED_TRACE(arguments);
    const CliRun r = run(arguments);
    EXPECT_EQ(r.status, 2) << r.output;
    EXPECT_NE(r.output.find(reason), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("ftncfm_distill: load"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(fs::exists(dir_->file("refused")));
}

// Issue 15: a write that fails (past the file-size limit: SIGXFSZ is ignored, not fatal; or the
// manifest's, here a folder where its temporary is renamed to) names the file, exits 1 and leaves
// the previous coreset's bag and manifest as they were, with no temporary beside them.
TEST_F(DistillCliTest, AFailedWriteLeavesThePreviousCoresetWhole) {
  const std::string out = dir_->file("kept");
  const std::string arguments = common() + " --method uniform_ncfm --ratio 0.2 --out " + out;
  ASSERT_EQ(run(arguments).status, 0);
  const auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string bag = bytes(out + "/coreset.bag"), manifest = bytes(out + "/manifest.json");
  const auto expectKept = [&](const CliRun& r, const std::string& reason) {
    EXPECT_EQ(r.status, 1) << r.output;
    EXPECT_NE(r.output.find(reason), std::string::npos) << r.output;
    EXPECT_EQ(bytes(out + "/coreset.bag"), bag);
    EXPECT_EQ(bytes(out + "/manifest.json"), manifest);
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(out)) names.insert(entry.path().filename());
    EXPECT_EQ(names, (std::set<std::string>{"coreset.bag", "manifest.json"}));
  };
  const std::string other_seed = std::regex_replace(arguments, std::regex("--seed 5"), "--seed 6");
  expectKept(run(other_seed, "prlimit --fsize=" + std::to_string(bag.size() / 2) + " "),
             "cannot write bag " + out + "/coreset.bag.new: Error");
  fs::create_directories(out + "/manifest.json.new");
  expectKept(run(other_seed), "cannot write '" + out + "/manifest.json.new'");
}

// Issue 15: the same command again after a run that left its checkpoint (a finished one here; a
// killed one in scripts/faults_stage3_check.sh) resumes from it and writes the same coreset bag,
// byte for byte, as a run without a checkpoint.
TEST_F(DistillCliTest, TheSameCommandAgainResumesToTheSameBag) {
  const std::string arguments = common() + " --method uniform_ncfm --ratio 0.2 --iterations 6" +
                                " --checkpoint-every 2 --checkpoint " + dir_->file("same.ckpt");
  ASSERT_EQ(run(arguments + " --out " + dir_->file("same1")).status, 0);
  ASSERT_TRUE(fs::is_regular_file(dir_->file("same.ckpt")));
  const CliRun again = run(arguments + " --out " + dir_->file("same2"));
  ASSERT_EQ(again.status, 0) << again.output;
  const CliRun plain = run(common() + " --method uniform_ncfm --ratio 0.2 --iterations 6 --out " +
                           dir_->file("same3"));
  ASSERT_EQ(plain.status, 0) << plain.output;
  const auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  EXPECT_EQ(bytes(dir_->file("same2") + "/coreset.bag"),
            bytes(dir_->file("same1") + "/coreset.bag"));
  EXPECT_EQ(bytes(dir_->file("same3") + "/coreset.bag"),
            bytes(dir_->file("same1") + "/coreset.bag"));
}

}  // namespace
}  // namespace ftncfm::distill
