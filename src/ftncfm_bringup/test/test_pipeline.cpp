// The whole pipeline over ROS on a tiny recorded set (pipeline.test): run 1 is cut by killing
// distill_node mid-distillation and fails naming the stage; run 2 (distill_node restarted) skips
// every current stage, resumes the distillation from its checkpoint and finishes; every stage's
// output is checked, the coreset bag ingests, and an uninterrupted distillation that takes its
// weights from contrast_node's topic alone (the file moved away) gives the same coreset.
#include <ftncfm_msgs/DistillAction.h>
#include <ftncfm_msgs/DistillProgress.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <filesystem>
#include <fstream>

#include "../src/stage_action.h"
#include "ftncfm_bringup/pipeline_params.h"
#include "ftncfm_bringup/pipeline_runner.h"
#include "ftncfm_core/dataset_cache.h"
#include "ftncfm_core/test_support/file_bytes.h"
#include "ftncfm_core/test_support/temp_dir.h"
#include "ftncfm_ingest/bag_paths.h"
#include "ftncfm_ingest/ingest.h"

extern char** environ;

namespace ftncfm::bringup {
namespace {

namespace fs = std::filesystem;

// distill_node as distill.launch starts it, in a process of its own so the test can kill it.
class DistillNodeProcess {
 public:
  DistillNodeProcess() {
    const char* argv[] = {"rosrun",
                          "ftncfm_distill",
                          "distill_node",
                          "__name:=distill_node",
                          "~influence_records:=/contrast_node/records",
                          nullptr};
    if (posix_spawnp(&pid_, "rosrun", nullptr, nullptr, const_cast<char**>(argv), environ) != 0) {
      throw std::runtime_error("cannot start distill_node with rosrun");
    }
  }
  ~DistillNodeProcess() { kill(SIGINT); }
  void kill(int signal) {
    if (pid_ <= 0) return;
    ::kill(pid_, signal);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
};

using ftncfm::test::fileBytes;

TEST(Pipeline, EndToEndResumesAfterTheDistillNodeIsKilled) {
  ros::NodeHandle private_nh("~"), nh;
  test::TempDir tmp("pipeline");
  PipelineOptions options = loadPipelineOptions(private_nh);
  options.output_dir = tmp.file("run");
  const StageActions actions = loadStageActions(private_nh);
  const PipelineLayout layout(options.output_dir);

  // Run 1: distill_node is killed (SIGKILL: no cleanup) once the distillation is past a checkpoint.
  auto distill_node = std::make_unique<DistillNodeProcess>();
  std::atomic<pid_t> victim{distill_node->pid()};
  std::atomic<uint32_t> killed_at{0};
  ros::Subscriber progress = nh.subscribe<ftncfm_msgs::DistillProgress>(
      "/distill_node/distill_progress", 100, [&](const ftncfm_msgs::DistillProgressConstPtr& msg) {
        if (msg->run_name == "distill" && msg->iteration >= 25 && killed_at == 0) {
          killed_at = msg->iteration;
          ::kill(victim, SIGKILL);
        }
      });
  {
    PipelineRunner runner(private_nh, options, actions);
    try {
      runner.run();
      ADD_FAILURE() << "run 1 finished although distill_node was killed";
    } catch (const std::runtime_error& err) {
      EXPECT_NE(std::string(err.what()).find("stage distill"), std::string::npos) << err.what();
    }
  }
  distill_node->kill(SIGKILL);  // reaps the killed process
  ASSERT_GE(killed_at.load(), 25u);
  EXPECT_TRUE(fs::exists(layout.coreset_dir + "/distill.ckpt")) << "no NCFM checkpoint to resume";
  EXPECT_FALSE(fs::exists(layout.coreset_bag)) << "a killed distillation left a coreset";

  // Run 2: the same pipeline resumes.
  distill_node = std::make_unique<DistillNodeProcess>();
  PipelineOutcome outcome;
  {
    PipelineRunner runner(private_nh, options, actions);
    ASSERT_NO_THROW(outcome = runner.run());
  }
  for (const char* stage : {"record", "ingest", "guide", "influence", "counterexamples"}) {
    EXPECT_TRUE(outcome.stages_skipped.count(stage)) << stage << " was not skipped";
  }
  for (const char* stage : {"distill", "coreset_ingest", "train_coreset", "random_subset",
                            "random_ingest", "train_random", "train_full", "evaluate"}) {
    EXPECT_TRUE(outcome.stages_run.count(stage)) << stage << " did not run";
  }

  // Every stage's output.
  EXPECT_EQ(ingest::expandBagPaths({layout.demos}).size(), 8u);
  const Dataset data = loadDatasetCache(layout.dataset);
  EXPECT_GT(data.train_indices.size(), 0u);
  EXPECT_GT(data.validation_indices.size(), 0u);
  for (const std::string& file :
       {layout.guide, layout.influence, layout.refined, layout.coreset_manifest,
        layout.coreset_policy, layout.random_policy, layout.full_policy}) {
    EXPECT_GT(fs::file_size(file), 0u) << file;
  }
  EXPECT_NE(fileBytes(layout.refined).find("refined_weight"), std::string::npos);
  const Dataset coreset = loadDatasetCache(layout.coreset_dataset);  // the coreset bag ingested
  const size_t expected = static_cast<size_t>(0.1 * data.samples.size());
  EXPECT_GE(coreset.samples.size(), 2u);
  EXPECT_LE(coreset.samples.size(), expected + 2) << "one per task at least, ratio 0.1";
  EXPECT_EQ(loadDatasetCache(layout.random_dataset).samples.size(), coreset.samples.size());
  for (const char* row :
       {"| full data |", "| coreset (ftncfm) |", "| random subset |", "coreset bag: "}) {
    EXPECT_NE(outcome.table.find(row), std::string::npos) << row << " missing in\n"
                                                          << outcome.table;
  }
  EXPECT_EQ(outcome.outputs.at("coreset_bag"), layout.coreset_bag);

  // An uninterrupted distillation, weights from contrast_node's latched topic alone, gives the
  // same coreset as the resumed one.
  const std::string refined_away = layout.refined + ".away";
  fs::rename(layout.refined, refined_away);
  ftncfm_msgs::DistillGoal goal;
  goal.dataset_path = layout.dataset;
  goal.guide_path = layout.guide;
  goal.use_weights_topic = true;
  goal.weight_field = options.weight_field;
  goal.method = options.method;
  goal.data_ratio = options.ratio;
  goal.iterations = options.distill_iterations;
  goal.seed = options.seed;
  goal.output_dir = tmp.file("uninterrupted");
  goal.run_name = "uninterrupted";
  const auto result = callStageAction<ftncfm_msgs::DistillAction>(
      "reference", actions.distill, goal, 60.0, [](const ftncfm_msgs::Progress&) {});
  fs::rename(refined_away, layout.refined);
  ingest::IngestParams params;
  params.bag_paths = {result.output_bag};
  params.segmentation = ingest::Segmentation::kMarkers;  // as the pipeline ingests a coreset
  EXPECT_EQ(datasetId(ingest::ingestBags(params).dataset), datasetId(coreset))
      << "the resumed coreset differs from an uninterrupted one";
}

}  // namespace
}  // namespace ftncfm::bringup

int main(int argc, char** argv) {
  ros::init(argc, argv, "test_pipeline");
  ::testing::InitGoogleTest(&argc, argv);
  ros::AsyncSpinner spinner(2);
  spinner.start();
  const int result = RUN_ALL_TESTS();
  ros::shutdown();
  return result;
}
