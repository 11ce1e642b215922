// Stage records decide what a rerun skips; the plan's stages and options; the results table.
#include <gtest/gtest.h>

#include <fstream>

#include "ftncfm_bringup/pipeline_plan.h"
#include "ftncfm_bringup/results_table.h"
#include "ftncfm_bringup/stage_record.h"
#include "ftncfm_core/test_support/temp_dir.h"

namespace ftncfm::bringup {
namespace {

void writeFile(const std::string& path, const std::string& content) {
  std::ofstream out(path);
  out << content;
}

StageKey distillKey(const std::string& ratio) {
  return {"distill", {{"dataset", "0123456789abcdef"}}, {{"ratio", ratio}, {"seed", "42"}}};
}

TEST(StageRecord, CurrentOnlyWithTheSameKeyAndUnchangedOutputs) {
  test::TempDir tmp("stage_record", test::TempDir::kPerTest);
  const std::string output = tmp.file("coreset.bag"), record = tmp.file("distill.json");
  EXPECT_NE(whyNotCurrent(record, distillKey("0.05")).find("no record"), std::string::npos);

  writeFile(output, "coreset bytes");
  writeStageRecord(record, recordOutputs(distillKey("0.05"), {output}));
  EXPECT_EQ(whyNotCurrent(record, distillKey("0.05")), "");

  EXPECT_EQ(whyNotCurrent(record, distillKey("0.1")), "settings differ: ratio 0.05 -> 0.1");
  StageKey other_data = distillKey("0.05");
  other_data.inputs["dataset"] = "fedcba9876543210";
  EXPECT_NE(whyNotCurrent(record, other_data).find("inputs differ: dataset"), std::string::npos);
  StageKey other_stage = distillKey("0.05");
  other_stage.stage = "random_subset";
  EXPECT_NE(whyNotCurrent(record, other_stage), "");

  writeFile(output, "coreset bytes, half rewritten");
  EXPECT_NE(whyNotCurrent(record, distillKey("0.05")).find("changed"), std::string::npos);
  std::filesystem::remove(output);
  EXPECT_NE(whyNotCurrent(record, distillKey("0.05")).find("missing"), std::string::npos);

  writeFile(record, "{ not json");
  EXPECT_NE(whyNotCurrent(record, distillKey("0.05")).find("unreadable"), std::string::npos);
}

TEST(StageRecord, SecondsAreKeptButDoNotMakeAStageStale) {
  test::TempDir tmp("stage_record_seconds", test::TempDir::kPerTest);
  const std::string output = tmp.file("guide.ckpt"), record = tmp.file("guide.json");
  writeFile(output, "weights");
  StageRecord unmeasured = recordOutputs(distillKey("0.05"), {output});
  writeStageRecord(record, unmeasured);
  EXPECT_LT(recordedSeconds(record), 0);

  StageRecord measured = unmeasured;
  measured.seconds = 352.25;
  writeStageRecord(record, measured);
  EXPECT_DOUBLE_EQ(recordedSeconds(record), 352.25);
  EXPECT_EQ(whyNotCurrent(record, distillKey("0.05")), "");
  EXPECT_LT(recordedSeconds(tmp.file("absent.json")), 0);
}

TEST(StageRecord, AnOutputThatWasNotWrittenIsAnError) {
  test::TempDir tmp("stage_record_missing", test::TempDir::kPerTest);
  EXPECT_THROW(recordOutputs(distillKey("0.05"), {tmp.file("never.bag")}), std::runtime_error);
}

TEST(PipelinePlan, RecordsTheEmbeddedSetOnlyWithoutBags) {
  PipelineOptions options;
  std::vector<std::string> stages = pipelineStages(options);
  ASSERT_FALSE(stages.empty());
  EXPECT_EQ(stages.front(), "record");
  EXPECT_EQ(stages.back(), "evaluate");
  options.bags = {"a.bag"};
  options.random_subset = false;
  options.full_checkpoint = "full.ckpt";
  options.evaluate = false;
  stages = pipelineStages(options);
  const std::vector<std::string> expected = {"ingest", "guide", "influence", "counterexamples",
                                             "distill", "coreset_ingest", "train_coreset"};
  EXPECT_EQ(stages, expected);
}

TEST(PipelinePlan, BadOptionsAreRefusedByName) {
  const auto refused = [](const std::function<void(PipelineOptions&)>& change,
                          const std::string& name) {
    PipelineOptions options;
    change(options);
    try {
      options.validate();
      ADD_FAILURE() << name << " accepted";
    } catch (const std::invalid_argument& err) {
      EXPECT_NE(std::string(err.what()).find(name), std::string::npos) << err.what();
    }
  };
  PipelineOptions().validate();
  refused([](PipelineOptions& o) { o.ratio = 0; }, "ratio");
  refused([](PipelineOptions& o) { o.ratio = 1.5; }, "ratio");
  refused([](PipelineOptions& o) { o.method = "kmeans"; }, "method");
  refused([](PipelineOptions& o) { o.weight_field = "score"; }, "weight_field");
  refused([](PipelineOptions& o) { o.beta = -1; }, "beta");
  refused([](PipelineOptions& o) { o.guide_fraction = 0; }, "guide_fraction");
  refused([](PipelineOptions& o) { o.output_dir = ""; }, "output_dir");
  refused([](PipelineOptions& o) { o.evaluation_episodes = 0; }, "evaluation_episodes");
}

TEST(PipelinePlan, LayoutPutsEveryOutputUnderTheOutputFolder) {
  const PipelineLayout layout("/tmp/run");
  for (const std::string& path :
       {layout.dataset, layout.guide, layout.influence, layout.refined, layout.coreset_bag,
        layout.coreset_dataset, layout.random_bag, layout.coreset_policy, layout.full_policy,
        layout.results_table, layout.record("distill")}) {
    EXPECT_EQ(path.rfind("/tmp/run/", 0), 0u) << path;
  }
  EXPECT_NE(layout.coreset_bag, layout.random_bag);
}

TEST(ResultsTable, EveryRowWithItsRateTimeAndTheCoresetPath) {
  ResultRow full{"full data", true, 0.75, {{"reach", 1.0}, {"push", 0.5}}, 5, 1500, 2000, 300.5,
                 "full.ckpt", "trained here"};
  ResultRow coreset{"coreset (ftncfm)", true, 0.25, {{"reach", 0.6}}, 5, 75, 400, 20.25,
                    "coreset.ckpt", ""};
  ResultRow absent;
  absent.policy = "random subset";
  absent.present = false;
  absent.note = "switched off";
  const std::string table = resultsTable({full, coreset, absent}, "/out/coreset/coreset.bag");
  EXPECT_NE(table.find("| full data | 0.75 | 0.50 | 1.00 | 5 | 1500 | 2000 | 300.5 |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("| coreset (ftncfm) | 0.25 | - | 0.60 |"), std::string::npos) << table;
  EXPECT_NE(table.find("| random subset | - | - | - | - | - | - | - | switched off |"),
            std::string::npos)
      << table;
  EXPECT_NE(table.find("coreset bag: /out/coreset/coreset.bag"), std::string::npos);
  EXPECT_NE(resultsJson({full}, "x.bag").find("\"train_seconds\": 300.5"), std::string::npos);
}

}  // namespace
}  // namespace ftncfm::bringup
