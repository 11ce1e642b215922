// Independent tasks (DistillParams::independent_tasks): the coreset made in one process equals the
// one assembled from tasks distilled elsewhere (a TaskDistiller per task, as distill workers do,
// finishing in any order), an interrupted run resumes per task to the same coreset, and the
// parameters a worker receives as JSON come back unchanged.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "ftncfm_core/checksum.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_distill/coreset_job.h"
#include "ftncfm_distill/task_distillation.h"
#include "ftncfm_models/test_support/tiny_model.h"

namespace ftncfm::distill {
namespace {

class TaskDistillationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new ftncfm::test::TempDir("task_distillation");
    files_ = ftncfm::test::writeModelFixture(dir_->str());
  }
  static void TearDownTestSuite() { delete dir_; }

  static CoresetJobSpec spec(const std::string& name) {
    CoresetJobSpec s;
    s.dataset_path = files_.dataset_path;
    s.guide_path = files_.model_path;
    s.method = "uniform_ncfm";
    s.out_dir = dir_->file(name);
    s.params.ratio = 0.2;
    s.params.seed = 11;
    s.params.max_iterations = 4;
    s.params.plateau_window = 0;
    s.params.psi.frequencies = 32;
    s.params.independent_tasks = true;
    s.params.checkpoint_every = 1;
    return s;
  }

  static nlohmann::json manifestSamples(const CoresetJobResult& result) {
    std::ifstream in(result.manifest_path);
    return nlohmann::json::parse(in).at("samples");
  }

  static ftncfm::test::TempDir* dir_;
  static ftncfm::test::ModelFixtureFiles files_;
};

ftncfm::test::TempDir* TaskDistillationTest::dir_ = nullptr;
ftncfm::test::ModelFixtureFiles TaskDistillationTest::files_;

TEST(TaskParams, JsonRoundTripsEveryParameter) {
  DistillParams p;
  p.ratio = 0.125;
  p.seed = 18446744073709551557ull;  // above 2^63: a worker must get the same seed
  p.independent_tasks = true;
  p.max_iterations = 77;
  p.real_side = RealSide::kSampled;
  p.init = SyntheticInit::kGaussian;
  p.psi.norm = PsiNorm::kBatchNorm;
  p.psi.frequencies = 96;
  p.loss.beta = 1.5;
  p.synthetic_schedule.kind = LrSchedule::kStep;
  p.psi_schedule.gamma = 0.25;
  p.checkpoint_path = "/tmp/x.ckpt";
  p.device = "cuda:1";
  p.synthesize.actions = false;  // a worker must keep the labels as the coordinator was asked
  const std::string text = paramsJson(p);
  EXPECT_EQ(paramsJson(paramsFromJson(text)), text);
  EXPECT_THROW(paramsFromJson("{}"), std::invalid_argument);
  EXPECT_THROW(paramsFromJson("not json"), std::invalid_argument);
}

TEST(TaskParams, EachTaskHasItsOwnSeedAndCheckpoint) {
  DistillParams run;
  run.seed = 7;
  run.checkpoint_path = "/d/distill.ckpt";
  const DistillParams a = taskParams(run, 0), b = taskParams(run, 1);
  EXPECT_NE(a.seed, b.seed);
  EXPECT_NE(a.seed, run.seed);
  EXPECT_EQ(a.checkpoint_path, "/d/distill.ckpt.task0");
  EXPECT_EQ(b.checkpoint_path, "/d/distill.ckpt.task1");
  run.checkpoint_path.clear();
  EXPECT_EQ(taskParams(run, 3).checkpoint_path, "");
}

TEST_F(TaskDistillationTest, TasksDistilledElsewhereGiveTheOneProcessCoreset) {
  const CoresetJobResult local = runCoresetJob(spec("local"));
  ASSERT_EQ(local.budgets.size(), 2u);

  // Each task on its own "worker" (a TaskDistiller loaded from the files, as distill_worker does),
  // the last task first; the assignment's checkpoint path is the worker's own.
  CoresetJobCallbacks callbacks;
  std::vector<uint32_t> seen;
  callbacks.distribute_tasks = [&](const std::vector<TaskAssignment>& assignments) {
    std::vector<TaskCoreset> results(assignments.size());
    for (size_t k = assignments.size(); k-- > 0;) {
      TaskDistiller worker(files_.dataset_path, files_.model_path);
      TaskAssignment a = assignments[k];
      a.params = paramsFromJson(paramsJson(a.params));  // what travels in RequestDistillTask
      a.params.checkpoint_path = dir_->file("worker_task" + std::to_string(k) + ".ckpt");
      results[k] = worker.distill(a);
      seen.push_back(a.task_index);
    }
    return results;
  };
  const CoresetJobResult distributed = runCoresetJob(spec("distributed"), callbacks);
  EXPECT_EQ(seen, (std::vector<uint32_t>{1, 0}));
  EXPECT_EQ(distributed.budgets, local.budgets);
  EXPECT_EQ(distributed.iterations, local.iterations);
  EXPECT_EQ(distributed.final_loss, local.final_loss);
  EXPECT_EQ(fileChecksum(distributed.bag_path), fileChecksum(local.bag_path));
  EXPECT_EQ(manifestSamples(distributed), manifestSamples(local));
}

TEST_F(TaskDistillationTest, AnInterruptedRunResumesEachTaskToTheSameCoreset) {
  const CoresetJobResult whole = runCoresetJob(spec("whole"));
  CoresetJobSpec interrupted = spec("interrupted");
  interrupted.params.checkpoint_path = dir_->file("interrupted.ckpt");
  CoresetJobCallbacks stop;
  int iterations = 0;
  stop.iteration = [&](const CoresetIteration&) { ++iterations; };
  stop.cancelled = [&] { return iterations >= 6; };  // in the second task
  EXPECT_THROW(runCoresetJob(interrupted, stop), std::runtime_error);
  EXPECT_TRUE(std::filesystem::exists(interrupted.params.checkpoint_path + ".task0"));
  EXPECT_TRUE(std::filesystem::exists(interrupted.params.checkpoint_path + ".task1"));
  EXPECT_FALSE(std::filesystem::exists(interrupted.out_dir + "/manifest.json"));
  const CoresetJobResult resumed = runCoresetJob(interrupted);
  EXPECT_EQ(fileChecksum(resumed.bag_path), fileChecksum(whole.bag_path));
  EXPECT_EQ(manifestSamples(resumed), manifestSamples(whole));
}

TEST_F(TaskDistillationTest, IndependentTasksAreAnotherTrajectoryThanOneSharedPsi) {
  CoresetJobSpec shared = spec("shared");
  shared.params.independent_tasks = false;
  const CoresetJobResult a = runCoresetJob(shared);
  const CoresetJobResult b = runCoresetJob(spec("independent"));
  EXPECT_EQ(a.budgets, b.budgets);
  EXPECT_NE(fileChecksum(a.bag_path), fileChecksum(b.bag_path));
}

TEST_F(TaskDistillationTest, AWrongAssignmentIsRefusedWithTheReason) {
  TaskDistiller worker(files_.dataset_path, files_.model_path);
  TaskAssignment a;
  a.task_index = 0;
  a.task = "no such task";
  a.budget = 1;
  a.params.max_iterations = 1;
  try {
    worker.distill(a);
    FAIL() << "an unknown task was distilled";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("not in the data set"), std::string::npos);
  }
}

}  // namespace
}  // namespace ftncfm::distill
