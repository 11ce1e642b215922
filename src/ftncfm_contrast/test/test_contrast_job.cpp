// Stage 2 as a job (issue 11 items 2-5) on a small recorded data set: every elite gets a validated
// scene counterexample, its scores are the guide's gradient dot products, the weights follow the
// SPEC formula, cancel stops the job, and without scenes the language swap takes over.
#include <gtest/gtest.h>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <string>

#include <nlohmann/json.hpp>

#include "contrast_fixture.h"
#include "ftncfm_contrast/contrast_job.h"
#include "ftncfm_core/test_support/file_size_limit.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_influence/influence_engine.h"

namespace ftncfm::contrast {
namespace {

class ContrastJobTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new ftncfm::test::TempDir("contrast_job");
    fixture_ = new test::ContrastFixture(test::writeContrastFixture(tmp_->path()));
  }
  static void TearDownTestSuite() {
    delete fixture_;
    delete tmp_;
  }

  static ContrastJobParams params() {
    ContrastJobParams p;
    p.dataset_path = fixture_->dataset_path;
    p.model_path = fixture_->model_path;
    p.influence_path = fixture_->influence_path;
    p.render_width = p.render_height = test::kFixtureRenderSize;
    p.seed = 3;
    return p;
  }

  static ftncfm::test::TempDir* tmp_;
  static test::ContrastFixture* fixture_;
};
ftncfm::test::TempDir* ContrastJobTest::tmp_ = nullptr;
test::ContrastFixture* ContrastJobTest::fixture_ = nullptr;

TEST_F(ContrastJobTest, EveryEliteGetsASceneCounterexampleAndTheSpecWeights) {
  ASSERT_GT(fixture_->elites, 3u);
  ContrastJob job(params());
  CancelToken never;
  std::vector<Progress> feedback;
  const auto refined = job.run([&](const Progress& p) { feedback.push_back(p); }, never);
  const ContrastStats& st = job.stats();
  EXPECT_EQ(st.elites, fixture_->elites);
  EXPECT_EQ(st.scene + st.language + st.unrefined, st.elites);
  EXPECT_EQ(st.language, 0u);
  EXPECT_GE(st.scene, st.elites - st.elites / 4) << "most elites must find a valid scene template";

  // Score_i is the guide's g_test^T g_i, recomputed here with the engine directly.
  influence::InfluenceEngine engine(fixture_->dataset_path, fixture_->model_path);
  const Dataset& data = engine.dataset();
  std::map<std::string, std::vector<size_t>> validation;
  for (size_t i : data.validation_indices) validation[data.samples[i].task].push_back(i);

  const auto& stage_one = job.stageOneRecords();
  std::map<std::string, double> probability_sum;
  for (size_t r = 0; r < refined.records.size(); ++r) {
    const auto& row = refined.records[r];
    const auto& before = stage_one.records[r];
    probability_sum[row.task] += row.sampling_probability;
    EXPECT_GE(row.sampling_probability, 0.0);
    if (!row.elite || row.counterexample_template.empty()) {
      EXPECT_EQ(row.refined_weight, before.base_score) << row.id.str();
      continue;
    }
    const auto g = engine.meanGradient(validation.at(row.task));
    EXPECT_NEAR(row.score_i, engine.score({row.sample_index}, g, 1).front(),
                1e-9 * (1 + std::abs(row.score_i)));
    const double factor = 1.0 + std::tanh(1.0 * row.delta);
    EXPECT_NEAR(row.refined_weight, before.base_score * factor,
                1e-12 * (1 + std::abs(row.refined_weight)));
    EXPECT_GE(factor, 0.0);
    EXPECT_LE(factor, 2.0);
    EXPECT_NE(row.score_i, row.score_contrast)
        << "the counterexample changed nothing the guide sees";
  }
  for (const auto& [task, sum] : probability_sum) EXPECT_NEAR(sum, 1.0, 1e-9) << task;
  // sigma is the RMS of the differences, so the deltas have RMS 1.
  double squares = 0;
  size_t refined_elites = 0;
  for (const auto& row : refined.records) {
    if (row.elite && !row.counterexample_template.empty())
      squares += row.delta * row.delta, ++refined_elites;
  }
  ASSERT_GT(refined_elites, 0u);
  EXPECT_NEAR(std::sqrt(squares / refined_elites), 1.0, 1e-9);
  EXPECT_TRUE(refined.contrast.refined);
  EXPECT_EQ(refined.contrast.scene_counterexamples, st.scene);

  // Feedback counts the elites up to all of them.
  ASSERT_FALSE(feedback.empty());
  uint64_t last = 0;
  for (const auto& p : feedback) {
    if (p.stage != "counterexamples") continue;
    EXPECT_GE(p.done, last);
    last = p.done;
    EXPECT_EQ(p.total, st.elites);
  }
  EXPECT_EQ(last, st.elites);
  EXPECT_EQ(feedback.back().stage, "refine");

  // The validation summary has the keys.
  const auto summary = nlohmann::json::parse(validationJson(st));
  EXPECT_EQ(summary.at("elites"), st.elites);
  ASSERT_TRUE(summary.at("per_template").is_object());
  for (const auto& [name, t] : summary.at("per_template").items()) {
    EXPECT_TRUE(t.contains("count") && t.contains("valid_fraction") &&
                t.contains("fraction_original_more_helpful"))
        << name;
  }
}

TEST_F(ContrastJobTest, BetaZeroLeavesScoreBase) {
  ContrastJobParams p = params();
  p.refinement.beta = 0.0;
  ContrastJob job(p);
  CancelToken never;
  const auto refined = job.run({}, never);
  for (size_t r = 0; r < refined.records.size(); ++r) {
    EXPECT_EQ(refined.records[r].refined_weight, job.stageOneRecords().records[r].base_score);
  }
}

TEST_F(ContrastJobTest, CancelStopsBetweenElites) {
  ContrastJob job(params());
  CancelToken cancel;
  uint64_t done_at_cancel = 0;
  EXPECT_THROW(job.run(
                   [&](const Progress& p) {
                     if (p.stage == "counterexamples" && p.done == 1) {
                       cancel.cancel();
                       done_at_cancel = p.done;
                     }
                   },
                   cancel),
               Cancelled);
  EXPECT_EQ(done_at_cancel, 1u);
  EXPECT_LT(job.outcomes().size(), fixture_->elites);
}

// A run stopped midway (cancel here; a kill leaves the same journal) and run again computes only
// the rest and gives the uninterrupted run's records bit for bit; other settings discard it.
TEST_F(ContrastJobTest, AnInterruptedRunResumesFromItsJournalToTheSameRecords) {
  ContrastJobParams p = params();
  p.output_path = tmp_->file("resume/refined.json");
  CancelToken never;
  influence::InfluenceResults uninterrupted;
  std::string uninterrupted_summary;
  {
    ContrastJobParams q = p;
    q.output_path.clear();  // no journal
    ContrastJob job(q);
    uninterrupted = job.run({}, never);
    uninterrupted_summary = validationJson(job.stats());
  }
  {
    ContrastJob job(p);
    CancelToken cancel;
    EXPECT_THROW(job.run(
                     [&](const Progress& pr) {
                       if (pr.stage == "counterexamples" && pr.done == 3) cancel.cancel();
                     },
                     cancel),
                 Cancelled);
  }
  ASSERT_TRUE(std::filesystem::exists(p.output_path + ".journal"));
  ContrastJob resumed(p);
  const auto records = resumed.run({}, never);
  EXPECT_EQ(resumed.stats().restored, 3u);
  ASSERT_EQ(records.records.size(), uninterrupted.records.size());
  for (size_t r = 0; r < records.records.size(); ++r) {
    EXPECT_EQ(records.records[r].score_i, uninterrupted.records[r].score_i);
    EXPECT_EQ(records.records[r].score_contrast, uninterrupted.records[r].score_contrast);
    EXPECT_EQ(records.records[r].refined_weight, uninterrupted.records[r].refined_weight);
    EXPECT_EQ(records.records[r].counterexample_template,
              uninterrupted.records[r].counterexample_template);
  }
  EXPECT_EQ(validationJson(resumed.stats()), uninterrupted_summary);
  resumed.removeJournal();
  EXPECT_FALSE(std::filesystem::exists(p.output_path + ".journal"));

  // Another counterexample seed: the journal of the first is not used.
  ContrastJob first(p);
  first.run({}, never);
  ContrastJobParams other = p;
  other.seed = p.seed + 1;
  ContrastJob second(other);
  second.run({}, never);
  EXPECT_EQ(second.stats().restored, 0u);
}

// Issue 15 item 6, disk full on an output: past a file-size limit the journal's write fails with
// an error naming it (SIGXFSZ, left at its default here as in a fresh process, killed the run
// without a word before the job ignored it), and the same job without the limit resumes from
// the lines that were written, to the records of an uninterrupted run.
TEST_F(ContrastJobTest, AFileSizeLimitIsAnErrorNamingTheJournalAndTheRunResumes) {
  ContrastJobParams p = params();
  p.output_path = tmp_->file("limited/refined.json");
  CancelToken never;
  influence::InfluenceResults uninterrupted;
  {
    ContrastJobParams q = p;
    q.output_path.clear();
    uninterrupted = ContrastJob(q).run({}, never);
  }
  std::signal(SIGXFSZ, SIG_DFL);
  std::string error;
  {
    ContrastJob job(p);
    ftncfm::test::FileSizeLimit limit(1500);
    ASSERT_TRUE(limit.ok());
    try {
      job.run({}, never);
    } catch (const std::runtime_error& e) {
      error = e.what();
    }
  }
  EXPECT_EQ(error.rfind("cannot write the ", 0), 0u) << error;
  EXPECT_NE(error.find("'" + p.output_path + ".journal': File too large"), std::string::npos)
      << error;
  const auto kept = std::filesystem::file_size(p.output_path + ".journal");
  EXPECT_LE(kept, 1500u);
  ContrastJob resumed(p);
  const auto records = resumed.run({}, never);
  EXPECT_GT(resumed.stats().restored, 0u);
  ASSERT_EQ(records.records.size(), uninterrupted.records.size());
  for (size_t r = 0; r < records.records.size(); ++r) {
    EXPECT_EQ(records.records[r].refined_weight, uninterrupted.records[r].refined_weight) << r;
  }
}

TEST_F(ContrastJobTest, LanguageSwapsWhenForcedKeepTheImage) {
  ContrastJobParams p = params();
  p.language = LanguageCounterexamples::kAlways;
  ContrastJob job(p);
  CancelToken never;
  const auto refined = job.run({}, never);
  EXPECT_EQ(job.stats().scene, 0u);
  EXPECT_GT(job.stats().language, 0u);
  for (const auto& row : refined.records) {
    if (!row.elite || row.counterexample_template.empty()) continue;
    EXPECT_EQ(row.counterexample_template.rfind("language:", 0), 0u) << row.counterexample_template;
  }
}

TEST_F(ContrastJobTest, RenderShowsOriginalAndCounterexampleOfAnySample) {
  ContrastJob job(params());
  const Dataset data = loadDatasetCache(fixture_->dataset_path);
  const Sample& s = data.samples[data.train_indices[data.train_indices.size() / 2]];
  const CounterexampleView view = job.render(s.id, "", 1);
  EXPECT_EQ(view.original.rgb, s.obs.image.rgb);
  EXPECT_EQ(view.image.width, s.obs.image.width);
  EXPECT_EQ(view.image.height, s.obs.image.height);
  EXPECT_NE(view.image.rgb, view.original.rgb);
  EXPECT_FALSE(view.template_used.empty());
  EXPECT_EQ(view.instruction, s.obs.instruction);
  EXPECT_EQ(nlohmann::json::parse(view.parse_json).at("instruction"), s.obs.instruction);

  EXPECT_THROW(job.render(SampleId{"nope.bag", 0, 0}, "", 1), std::invalid_argument);
  EXPECT_THROW(job.render(s.id, "no_such_template", 1), std::invalid_argument);
}

TEST(ContrastJobParamsTest, BadOptionsAreRefusedBeforeAnyWork) {
  ContrastJobParams p;
  p.refinement.beta = std::nan("");
  EXPECT_THROW(p.validateOptions(), std::invalid_argument);
  p.refinement.beta = -1;
  EXPECT_THROW(p.validateOptions(), std::invalid_argument);
  p.refinement.beta = 1;
  p.counterexamples_per_elite = 0;
  EXPECT_THROW(p.validateOptions(), std::invalid_argument);
  p.counterexamples_per_elite = 1;
  p.templates = {"teleport"};
  EXPECT_THROW(p.validateOptions(), std::invalid_argument);
  p.templates = {"position"};
  EXPECT_NO_THROW(p.validateOptions());
  p.dataset_path = "/nonexistent/data.ftds";
  EXPECT_THROW(p.validate(), std::invalid_argument);
}

TEST_F(ContrastJobTest, AnUnwritableOutputIsRefusedBeforeAnyWork) {
  ContrastJobParams p = params();
  // Under a regular file: no folder can be made there (tests may run as root, who writes anywhere).
  const std::string file = tmp_->file("a_file");
  std::ofstream(file) << "x";
  p.output_path = file + "/refined.json";
  try {
    p.validate();
    FAIL() << "an output under a regular file was accepted";
  } catch (const std::invalid_argument& err) {
    EXPECT_NE(std::string(err.what()).find("cannot be written"), std::string::npos) << err.what();
  }
  p.output_path = tmp_->file("new/folder/refined.json");
  EXPECT_NO_THROW(p.validate());
}

}  // namespace
}  // namespace ftncfm::contrast
