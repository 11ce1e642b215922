// training_job and feature_job without ROS, on the influence tests' tiny fixture.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>
#include <utility>

#include "ftncfm_core/checksum.h"
#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_models/feature_job.h"
#include "ftncfm_models/policy_model.h"
#include "ftncfm_models/test_support/tiny_model.h"
#include "ftncfm_models/training_job.h"

namespace ftncfm::models {
namespace {

namespace fs = std::filesystem;

class ModelJobsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    files_ = test::writeModelFixture(dir_);
    data_ = test::tinyTwoTaskDataset();
  }

  TrainingRunOptions tinyOptions() const {
    TrainingRunOptions options;
    options.config.model = test::tinyModelConfig(test::kFixtureModelWidth);
    options.config.batch_size = 8;
    options.config.eval_every = 4;
    options.config.log_every = 2;
    options.config.budget_steps = 6;
    options.config.print_progress = false;
    options.config.seed = 5;
    return options;
  }

  test::TempDir tmp_{"model_jobs", test::TempDir::kPerTest};
  std::string dir_ = tmp_.str();
  test::ModelFixtureFiles files_;
  Dataset data_;
};

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& error) {
    return error.what();
  }
  return "";
}

TEST_F(ModelJobsTest, SubsetByIndicesOrIdsAndItsErrors) {
  const TrainingSet whole = subsetTrainingSet(data_, {}, {});
  EXPECT_EQ(whole.train_indices, data_.train_indices);
  EXPECT_EQ(whole.validation_indices, data_.validation_indices);

  const std::vector<size_t> picked = {data_.train_indices[3], data_.train_indices[0],
                                      data_.train_indices[7]};
  std::vector<SampleId> ids;
  for (size_t i : picked) ids.push_back(data_.samples[i].id);
  EXPECT_EQ(subsetTrainingSet(data_, picked, {}).train_indices, picked);
  EXPECT_EQ(subsetTrainingSet(data_, {}, ids).train_indices, picked);
  EXPECT_EQ(subsetTrainingSet(data_, picked, {}).validation_indices, data_.validation_indices);

  const size_t validation = data_.validation_indices.front();
  EXPECT_NE(errorOf([&] { subsetTrainingSet(data_, {validation}, {}); }).find("validation split"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { subsetTrainingSet(data_, {9999}, {}); }).find("out of range"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              subsetTrainingSet(data_, {picked[0], picked[0]}, {});
            }).find("given twice"),
            std::string::npos);
  EXPECT_NE(errorOf([&] {
              subsetTrainingSet(data_, {}, {SampleId{"nobag", 0, 0}});
            }).find("nobag/0/0"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { subsetTrainingSet(data_, picked, ids); }).find("not both"),
            std::string::npos);
}

TEST_F(ModelJobsTest, TrainingJobOnASubsetIsTheLibrarysTrainOnIt) {
  TrainingJobSpec spec;
  spec.dataset_path = files_.dataset_path;
  spec.checkpoint_path = dir_ + "/out/policy.ckpt";
  spec.options = tinyOptions();
  spec.subset_indices = {data_.train_indices[1], data_.train_indices[2], data_.train_indices[5],
                         data_.train_indices[8], data_.train_indices[13]};
  int reports = 0;
  const auto job = runTrainingJob(
      spec, [&](const TrainingProgress&) { ++reports; }, nullptr);
  EXPECT_EQ(job.training.steps, 6);
  EXPECT_EQ(job.training.stop_reason, "budget");
  EXPECT_EQ(job.train_samples, 5u);
  EXPECT_EQ(job.dataset_id, datasetId(data_));
  EXPECT_EQ(reports, 3);

  TrainingSet set = TrainingSet::split(data_);
  set.train_indices = spec.subset_indices;
  const auto reference = train(set, spec.options.resolved());
  EXPECT_EQ(PolicyModel::load(spec.checkpoint_path).flatParameters(),
            reference.model.flatParameters());
  EXPECT_EQ(job.training.final_val_loss, reference.final_val_loss);
}

// A coreset is trained on all of its samples (even one its own split would hold out) and
// validated on the source data set's held-out episodes.
TEST_F(ModelJobsTest, CoresetTrainsOnAllItsSamplesValidatedOnTheSourceData) {
  Dataset coreset = data_;
  coreset.samples.clear();
  for (size_t k : {0, 3, 6, 9}) coreset.samples.push_back(data_.samples[data_.train_indices[k]]);
  coreset.train_indices = {0, 1, 2};
  coreset.validation_indices = {3};
  const std::string coreset_path = dir_ + "/coreset.ftncfmds";
  saveDatasetCache(coreset, coreset_path);

  TrainingJobSpec spec;
  spec.dataset_path = coreset_path;
  spec.validation_dataset_path = files_.dataset_path;
  spec.checkpoint_path = dir_ + "/coreset_policy.ckpt";
  spec.options = tinyOptions();
  const auto job = runTrainingJob(spec, {}, nullptr);
  EXPECT_EQ(job.train_samples, 4u);
  EXPECT_EQ(job.validation_dataset_id, datasetId(data_));
  ASSERT_FALSE(data_.validation_indices.empty());
  const PolicyModel trained = PolicyModel::load(spec.checkpoint_path);
  EXPECT_DOUBLE_EQ(job.training.final_val_loss, trained.loss(data_, data_.validation_indices));

  spec.subset_indices = {0};
  EXPECT_NE(errorOf([&] { runTrainingJob(spec, {}, nullptr); }).find("give no subset"),
            std::string::npos);
}

TEST_F(ModelJobsTest, TrainingJobGuideBudgetAndBadFiles) {
  TrainingJobSpec spec;
  spec.dataset_path = files_.dataset_path;
  spec.checkpoint_path = dir_ + "/guide.ckpt";
  spec.options = tinyOptions();
  spec.options.guide_of = 30;
  spec.options.guide_fraction = 0.1;
  EXPECT_EQ(runTrainingJob(spec, {}, nullptr).training.steps, 3);

  spec.dataset_path = dir_ + "/missing.ftncfmds";
  EXPECT_NE(errorOf([&] { runTrainingJob(spec, {}, nullptr); }).find("missing.ftncfmds"),
            std::string::npos);
  spec.dataset_path = files_.dataset_path;
  spec.options.config.resume_from = dir_ + "/no_state";
  EXPECT_NE(errorOf([&] { runTrainingJob(spec, {}, nullptr); }).find("no_state"),
            std::string::npos);
}

TEST_F(ModelJobsTest, CancelledTrainingJobLeavesAStateThatResumesExactly) {
  TrainingJobSpec spec;
  spec.dataset_path = files_.dataset_path;
  spec.checkpoint_path = dir_ + "/policy.ckpt";
  spec.options = tinyOptions();
  spec.options.config.budget_steps = 10;
  spec.options.config.checkpoint_path = dir_ + "/policy.state";
  const auto uninterrupted = runTrainingJob(spec, {}, nullptr);
  fs::remove(spec.checkpoint_path);
  fs::remove(spec.options.config.checkpoint_path);

  CancelToken
      cancel;  // set at the first report (step 2); no periodic checkpoint (checkpoint_every 0)
  EXPECT_THROW(runTrainingJob(
                   spec, [&](const TrainingProgress&) { cancel.cancel(); }, &cancel),
               Cancelled);
  EXPECT_FALSE(fs::exists(spec.checkpoint_path));
  ASSERT_TRUE(fs::exists(spec.options.config.checkpoint_path));
  spec.options.config.resume_from = spec.options.config.checkpoint_path;
  spec.options.config.checkpoint_path = dir_ + "/policy2.state";
  const auto resumed = runTrainingJob(spec, {}, nullptr);
  EXPECT_EQ(resumed.training.steps, 10);
  EXPECT_EQ(resumed.training.model.flatParameters(), uninterrupted.training.model.flatParameters());
}

// ftncfm_train as a script runs it: status and output (stdout and stderr).
std::pair<int, std::string> runTrainCli(const std::string& arguments, const std::string& dir,
                                        const std::string& prefix = "") {
  const std::string log = dir + "/cli.log";
  const std::string command =
      prefix + std::string(TRAIN_CLI) + " " + arguments + " > " + log + " 2>&1";
  const int raw = std::system(command.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, text.str()};
}

std::string tinyCliOptions() {
  return " --image-size 16 --cnn-channels 8,16 --d-model 16 --heads 2 --layers 1"
         " --feedforward 32 --action-hidden 16 --batch 4 --budget-steps 3 --threads 1";
}

// Issue 15: a missing input, an output that cannot be written and a bad number end the command at
// start with exit 2 and the option's name, before the data set is loaded (which, at the
// benchmark's size, is where the old command found an unwritable output only after training).
TEST_F(ModelJobsTest, TrainCliRefusesBadFilesAndNumbersBeforeLoading) {
  std::ofstream(dir_ + "/a_file") << "x";
  const std::string data = " --data " + files_.dataset_path + tinyCliOptions();
  const std::string out = " --out " + dir_ + "/policy.ckpt";
  const std::pair<std::string, std::string> bad[] = {
      {" --data " + dir_ + "/missing.ftds" + out, "--data '" + dir_ + "/missing.ftds' does not"},
      {data + out + " --validation-data " + dir_ + "/missing.ftds",
       "--validation-data '" + dir_ + "/missing.ftds' does not exist"},
      {data + out + " --resume " + dir_ + "/missing.state",
       "--resume '" + dir_ + "/missing.state'"},
      {data + " --out " + dir_ + "/a_file/policy.ckpt",
       "--out '" + dir_ + "/a_file/policy.ckpt' cannot be written (" + dir_ + "/a_file is not a"},
      {data + " --out " + dir_, "--out '" + dir_ + "' cannot be written (it is a folder)"},
      {data + out + " --state " + dir_ + "/a_file/s", "--state '" + dir_ + "/a_file/s' cannot be"},
      {data + out + " --result /dev/full", "--result '/dev/full' cannot be written (not a regular"},
      {data + out + " --before-decay-out " + dir_ + "/a_file/b", "--before-decay-out '"},
      {data + out + " --lr nan", "training option lr: bad value 'nan' (not a number)"},
      {data + out + " --max-steps 5.5", "training option max_steps: bad value '5.5'"},
      {data + out + " --heads 3", "ModelConfig.d_model (16) must be divisible by heads (3)"},
  };
  for (const auto& [arguments, reason] : bad) {
    SCOPED_TRACE(arguments);
    const auto [status, output] = runTrainCli(arguments, dir_);
    EXPECT_EQ(status, 2) << output;
    EXPECT_NE(output.find(reason), std::string::npos) << output;
    EXPECT_EQ(output.find("validation) from"), std::string::npos) << "loaded the data: " << output;
  }
  EXPECT_FALSE(fs::exists(dir_ + "/policy.ckpt"));
}

// Issue 15: past the file-size limit (RLIMIT_FSIZE; SIGXFSZ is ignored, not fatal) the command
// names the file and fails; the previous checkpoint and summary at those paths stay as they were
// and no temporary is left beside them.
TEST_F(ModelJobsTest, TrainCliReportsAFullDiskAndKeepsThePreviousFiles) {
  const std::string args = " --data " + files_.dataset_path + tinyCliOptions() + " --out " + dir_ +
                           "/policy.ckpt --result " + dir_ + "/result.json";
  const auto first = runTrainCli(args, dir_);
  ASSERT_EQ(first.first, 0) << first.second;
  const auto bytes = [](const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::string policy = bytes(dir_ + "/policy.ckpt"), result = bytes(dir_ + "/result.json");
  ASSERT_GT(policy.size(), 4096u);
  const auto full = runTrainCli(args + " --seed 9", dir_, "prlimit --fsize=4096 ");
  EXPECT_EQ(full.first, 1) << full.second;
  EXPECT_NE(full.second.find("cannot write '" + dir_ + "/policy.ckpt': File too large"),
            std::string::npos)
      << full.second;
  EXPECT_EQ(bytes(dir_ + "/policy.ckpt"), policy);
  EXPECT_EQ(bytes(dir_ + "/result.json"), result);
  for (const auto& entry : fs::directory_iterator(dir_)) {
    EXPECT_EQ(entry.path().filename().string().find(".tmp"), std::string::npos) << entry.path();
  }
}

TEST_F(ModelJobsTest, FeatureSetCoversEverySampleOnceWithTheModelsFeatures) {
  FeatureJobSpec spec{files_.dataset_path, files_.model_path, 5};
  uint64_t last_done = 0;
  const FeatureSet set = computeFeatureSet(
      spec, [&](const Progress& p) { last_done = p.done; }, CancelToken());
  const PolicyModel model = PolicyModel::load(files_.model_path);
  std::vector<size_t> all(data_.samples.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  const auto expected = model.features(data_, all);

  EXPECT_EQ(last_done, data_.samples.size());
  EXPECT_EQ(set.dataset_id, datasetId(data_));
  EXPECT_EQ(set.model_id, fileChecksum(files_.model_path));
  EXPECT_EQ(set.dimension,
            static_cast<uint32_t>(model.config().d_model + model.config().action_dim));
  EXPECT_EQ(set.total_samples, data_.samples.size());
  ASSERT_EQ(set.chunks.size(), (data_.samples.size() + 4) / 5);
  size_t next = 0;
  for (size_t c = 0; c < set.chunks.size(); ++c) {
    const auto& chunk = set.chunks[c];
    EXPECT_EQ(chunk.index, c);
    EXPECT_LE(chunk.h.size(), 5u);
    for (size_t i = 0; i < chunk.h.size(); ++i, ++next) {
      EXPECT_EQ(chunk.ids[i], data_.samples[next].id);
      EXPECT_EQ(chunk.tasks[i], data_.samples[next].task);
      ASSERT_EQ(chunk.h[i].size(), set.dimension);
      for (size_t k = 0; k < set.dimension; ++k) {
        EXPECT_NEAR(chunk.h[i][k], expected[next][k], 1e-6) << c << " " << i << " " << k;
      }
    }
  }
  EXPECT_EQ(next, data_.samples.size());

  CancelToken cancelled;
  cancelled.cancel();
  EXPECT_THROW(computeFeatureSet(spec, {}, cancelled), Cancelled);
  spec.chunk_size = 0;
  EXPECT_THROW(computeFeatureSet(spec, {}, CancelToken()), std::invalid_argument);
  spec = FeatureJobSpec{files_.dataset_path, dir_ + "/missing.ckpt", 5};
  EXPECT_NE(errorOf([&] { computeFeatureSet(spec, {}, CancelToken()); }).find("missing.ckpt"),
            std::string::npos);
}

}  // namespace
}  // namespace ftncfm::models
