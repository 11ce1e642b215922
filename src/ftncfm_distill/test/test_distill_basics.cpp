// The torch-free parts of the distillation library: per-task budgets, schedules, the plateau rule,
// seed streams, atomic files, the checkpoint container and parameter checks.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numeric>
#include <set>
#include <stdexcept>

#include "ftncfm_distill/atomic_file.h"
#include "ftncfm_distill/distill_checkpoint.h"
#include "ftncfm_distill/distill_params.h"
#include "ftncfm_distill/lr_schedule.h"
#include "ftncfm_distill/plateau_tracker.h"
#include "ftncfm_distill/seed_stream.h"
#include "ftncfm_distill/task_budgets.h"

namespace ftncfm {
namespace distill {
namespace {

std::filesystem::path scratchDir(const std::string& name) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("ftncfm_distill_" + name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

int64_t sum(const std::vector<int64_t>& values) {
  return std::accumulate(values.begin(), values.end(), int64_t{0});
}

TEST(TaskBudgets, ProportionalToCounts) {
  const std::vector<int64_t> budgets = taskBudgets({1000, 2000, 3000, 4000}, 0.05);
  EXPECT_EQ(budgets, (std::vector<int64_t>{50, 100, 150, 200}));
}

TEST(TaskBudgets, AtLeastOnePerTaskAndSumCloseToRatioTimesTotal) {
  const std::vector<int64_t> counts = {5537, 12, 3, 49665, 700, 1};
  for (double ratio : {0.01, 0.05, 0.1, 0.5, 1.0}) {
    const std::vector<int64_t> budgets = taskBudgets(counts, ratio);
    const double total = ratio * static_cast<double>(sum(counts));
    for (size_t t = 0; t < counts.size(); ++t) {
      EXPECT_GE(budgets[t], 1) << "ratio " << ratio << " task " << t;
      EXPECT_LE(budgets[t], counts[t]);
      // Within one sample of the task's quota, except where the floor of one lifts it.
      EXPECT_LE(std::abs(static_cast<double>(budgets[t]) -
                         std::max(1.0, ratio * static_cast<double>(counts[t]))),
                1.0);
    }
    // round(eta N) split exactly, plus at most one per task raised to its minimum of one.
    EXPECT_GE(sum(budgets), std::llround(total));
    EXPECT_LE(sum(budgets), std::llround(total) + static_cast<int64_t>(counts.size()));
  }
  EXPECT_EQ(taskBudgets(counts, 1.0), counts);
}

TEST(TaskBudgets, LargestRemainderHitsTheRoundedTotal) {
  // Quotas 3.4, 3.3, 3.3: total round(10) = 10, floor 3 each, the largest remainder gets one.
  EXPECT_EQ(taskBudgets({34, 33, 33}, 0.1), (std::vector<int64_t>{4, 3, 3}));
  EXPECT_EQ(sum(taskBudgets({101, 57, 999, 13}, 0.07)), std::llround(0.07 * (101 + 57 + 999 + 13)));
}

TEST(TaskBudgets, EmptyTasksGetNothingAndBadRatiosThrow) {
  EXPECT_EQ(taskBudgets({0, 10}, 0.5), (std::vector<int64_t>{0, 5}));
  EXPECT_EQ(taskBudgets({}, 0.5), std::vector<int64_t>{});
  EXPECT_THROW(taskBudgets({10}, 0.0), std::invalid_argument);
  EXPECT_THROW(taskBudgets({10}, 1.5), std::invalid_argument);
  EXPECT_THROW(taskBudgets({10}, -0.1), std::invalid_argument);
  EXPECT_THROW(taskBudgets({-1}, 0.5), std::invalid_argument);
}

TEST(LrSchedule, ConstantCosineStep) {
  ScheduleParams schedule;
  schedule.kind = LrSchedule::kConstant;
  EXPECT_DOUBLE_EQ(scheduledLr(schedule, 0.1, 57, 100), 0.1);
  schedule.kind = LrSchedule::kCosine;
  schedule.min_lr_fraction = 0.1;
  EXPECT_DOUBLE_EQ(scheduledLr(schedule, 0.1, 0, 100), 0.1);
  EXPECT_NEAR(scheduledLr(schedule, 0.1, 50, 100), 0.1 * (0.1 + 0.9 * 0.5), 1e-15);
  EXPECT_NEAR(scheduledLr(schedule, 0.1, 100, 100), 0.01, 1e-15);
  for (int64_t i = 1; i <= 100; ++i) {
    EXPECT_LE(scheduledLr(schedule, 0.1, i, 100), scheduledLr(schedule, 0.1, i - 1, 100));
  }
  schedule.kind = LrSchedule::kStep;
  schedule.step_size = 10;
  schedule.gamma = 0.5;
  EXPECT_DOUBLE_EQ(scheduledLr(schedule, 0.1, 9, 100), 0.1);
  EXPECT_DOUBLE_EQ(scheduledLr(schedule, 0.1, 10, 100), 0.05);
  EXPECT_DOUBLE_EQ(scheduledLr(schedule, 0.1, 25, 100), 0.025);
}

TEST(PlateauTracker, StopsAfterPatienceWindowsWithoutImprovement) {
  PlateauTracker tracker(/*window=*/2, /*patience=*/2, /*min_improvement=*/0.1);
  // Window means: 1.0 (best), 0.8 (best), 0.75 (< 10 % better: stale 1), 0.9 (stale 2: stop).
  const std::vector<double> losses = {1.0, 1.0, 0.8, 0.8, 0.75, 0.75, 0.9, 0.9};
  std::vector<bool> stops;
  for (double loss : losses) stops.push_back(tracker.update(loss));
  EXPECT_EQ(stops, (std::vector<bool>{false, false, false, false, false, false, false, true}));
  EXPECT_DOUBLE_EQ(tracker.state().best, 0.8);
  EXPECT_EQ(tracker.state().stale_windows, 2);
}

TEST(PlateauTracker, StateRoundTripDecidesTheSame) {
  PlateauTracker a(3, 2, 0.01);
  for (double loss : {1.0, 0.9, 0.95, 0.7}) a.update(loss);
  PlateauTracker b(3, 2, 0.01);
  b.setState(a.state());
  for (double loss : {0.8, 0.75, 0.7, 0.72, 0.71, 0.73, 0.7, 0.7, 0.7}) {
    EXPECT_EQ(a.update(loss), b.update(loss));
  }
}

TEST(PlateauTracker, WindowZeroNeverStops) {
  PlateauTracker tracker(0, 1, 0.0);
  for (int i = 0; i < 100; ++i) EXPECT_FALSE(tracker.update(1.0));
}

TEST(SeedStream, DistinctPerStreamAndIndexAndStable) {
  std::set<uint64_t> seen;
  for (uint64_t index = 0; index < 100; ++index) {
    for (SeedStream stream : {SeedStream::kIteration, SeedStream::kInit, SeedStream::kPsiInit}) {
      const uint64_t value = deriveSeed(42, stream, index);
      EXPECT_LT(value, uint64_t{1} << 63);
      EXPECT_TRUE(seen.insert(value).second);
      EXPECT_EQ(value, deriveSeed(42, stream, index));
    }
  }
  EXPECT_NE(deriveSeed(42, SeedStream::kIteration, 0), deriveSeed(43, SeedStream::kIteration, 0));
}

TEST(AtomicFile, WritesReplacesAndLeavesNoTemporary) {
  const auto dir = scratchDir("atomic");
  const std::string path = (dir / "sub" / "file.bin").string();
  writeFileAtomically(path, std::string("first\0bytes", 11));
  EXPECT_EQ(readFile(path), std::string("first\0bytes", 11));
  writeFileAtomically(path, "second");
  EXPECT_EQ(readFile(path), "second");
  size_t entries = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir / "sub")) {
    (void)entry;
    ++entries;
  }
  EXPECT_EQ(entries, 1u);
  EXPECT_THROW(readFile((dir / "missing").string()), std::runtime_error);
  EXPECT_THROW(writeFileAtomically("/proc/no/such/dir/file", "x"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(DistillCheckpoint, RoundTripAndRejectsCorruption) {
  const auto dir = scratchDir("container");
  const std::string path = (dir / "run.ckpt").string();
  DistillCheckpoint checkpoint;
  checkpoint.header = R"({"iteration": 7})";
  checkpoint.blobs["tensors"] = std::string("\x00\x01\x02 binary", 10);
  checkpoint.blobs["other"] = "";
  writeDistillCheckpoint(path, checkpoint);
  const DistillCheckpoint loaded = readDistillCheckpoint(path);
  EXPECT_EQ(loaded.header, checkpoint.header);
  EXPECT_EQ(loaded.blobs, checkpoint.blobs);

  std::string bytes = readFile(path);
  bytes[bytes.size() / 2] ^= 0x40;
  writeFileAtomically(path, bytes);
  EXPECT_THROW(readDistillCheckpoint(path), std::runtime_error);
  writeFileAtomically(path, bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(readDistillCheckpoint(path), std::runtime_error);
  writeFileAtomically(path, "not a checkpoint at all, just text");
  EXPECT_THROW(readDistillCheckpoint(path), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(DistillParams, DefaultsAreValidAndBadValuesAreRejected) {
  DistillParams params;
  EXPECT_NO_THROW(validate(params));
  EXPECT_DOUBLE_EQ(params.loss.alpha, 0.5);
  EXPECT_DOUBLE_EQ(params.loss.beta, 0.5);
  EXPECT_DOUBLE_EQ(params.loss.phase_clamp, 1e-12);
  EXPECT_EQ(params.psi.norm, PsiNorm::kLayerNorm);
  auto rejects = [](auto change) {
    DistillParams p;
    change(p);
    EXPECT_THROW(validate(p), std::invalid_argument);
  };
  rejects([](DistillParams& p) { p.ratio = 0.0; });
  rejects([](DistillParams& p) { p.ratio = 1.01; });
  rejects([](DistillParams& p) { p.max_iterations = 0; });
  rejects([](DistillParams& p) { p.synthetic_batch = 0; });
  rejects([](DistillParams& p) { p.psi.frequencies = 0; });
  rejects([](DistillParams& p) { p.loss.phase_clamp = 0.0; });
  rejects([](DistillParams& p) { p.psi_momentum = 1.0; });
  rejects([](DistillParams& p) { p.synthetic_lr = -1.0; });
  rejects([](DistillParams& p) { p.synthesize = {false, false, false}; });
}

TEST(DistillParams, NamesRoundTripAndTrajectoryIgnoresCheckpointSettings) {
  for (RealSide v : {RealSide::kWeighted, RealSide::kSampled}) {
    EXPECT_EQ(parseRealSide(toString(v)), v);
  }
  for (PsiNorm v : {PsiNorm::kLayerNorm, PsiNorm::kBatchNorm})
    EXPECT_EQ(parsePsiNorm(toString(v)), v);
  for (SyntheticInit v : {SyntheticInit::kRealByP, SyntheticInit::kGaussian}) {
    EXPECT_EQ(parseSyntheticInit(toString(v)), v);
  }
  for (LrSchedule v : {LrSchedule::kConstant, LrSchedule::kCosine, LrSchedule::kStep}) {
    EXPECT_EQ(parseLrSchedule(toString(v)), v);
  }
  EXPECT_THROW(parseRealSide("bogus"), std::invalid_argument);
  DistillParams a;
  DistillParams b;
  b.checkpoint_path = "/tmp/x";
  b.checkpoint_every = 3;
  EXPECT_EQ(trajectoryJson(a), trajectoryJson(b));
  EXPECT_NE(paramsJson(a), paramsJson(b));
  b.seed = 7;
  EXPECT_NE(trajectoryJson(a), trajectoryJson(b));
}

}  // namespace
}  // namespace distill
}  // namespace ftncfm
