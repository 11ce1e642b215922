// influence_coordinator + K influence_workers (K and the scoring method from the launch file):
// bitwise the single-process scores of that method, every sample exactly once, files fetched over
// ROS, records and summary latched.
#include <ftncfm_msgs/InfluenceRecordArray.h>
#include <ftncfm_msgs/InfluenceSummary.h>

#include <algorithm>
#include <mutex>
#include <set>

#include "ftncfm_core/blob_cache.h"
#include "influence_node_client.h"

namespace ftncfm::influence {
namespace {

namespace fs = std::filesystem;

TEST(InfluenceNodes, KWorkersGiveTheSingleProcessScoresBitForBit) {
  ros::NodeHandle nh, pnh("~");
  int workers = 0;
  std::string work_root;
  ASSERT_TRUE(pnh.getParam("workers", workers));
  ASSERT_TRUE(pnh.getParam("work_root", work_root));
  const auto method = scoringMethodFromName(pnh.param<std::string>("scoring_method", "forward"));
  // Workers fetch only once a shard is assigned: start from empty caches to force a fresh fetch.
  // Workers starting up may create their directories meanwhile, so removal is retried.
  std::error_code removed;
  for (int attempt = 0; attempt < 50; ++attempt) {
    fs::remove_all(work_root, removed);
    if (!removed) break;
    ros::WallDuration(0.1).sleep();
  }
  ASSERT_FALSE(removed) << "cannot empty " << work_root << ": " << removed.message();

  const std::string dir = test::scratchDir("influence_nodes");
  const auto files = test::writeModelFixture(dir);
  const auto reference = test::referenceScores(files, method);
  if (method == ScoringMethod::kCentralDifference) {
    // The method must be told apart by the scores: workers that ignored it would score exactly.
    ASSERT_NE(reference, test::referenceScores(files, ScoringMethod::kExact));
  }

  std::mutex mutex;
  ftncfm_msgs::InfluenceRecordArray records;
  ftncfm_msgs::InfluenceSummary summary;
  auto records_sub = nh.subscribe<ftncfm_msgs::InfluenceRecordArray>(
      "/influence_coordinator/records", 1,
      [&](const ftncfm_msgs::InfluenceRecordArray::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        records = *msg;
      });
  auto summary_sub = nh.subscribe<ftncfm_msgs::InfluenceSummary>(
      "/influence_coordinator/summary", 1, [&](const ftncfm_msgs::InfluenceSummary::ConstPtr& msg) {
        std::lock_guard<std::mutex> lock(mutex);
        summary = *msg;
      });

  test::ScoreClient client("/influence_coordinator/score_influence");
  ASSERT_TRUE(client.connect(60.0));
  const std::string output = dir + "/out/influence.json";
  ASSERT_NE(client.run(test::tinyGoal(files, output), 180.0),
            actionlib::SimpleClientGoalState::LOST);
  std::vector<ftncfm_msgs::Progress> feedback;
  for (const auto& f : client.feedback()) feedback.push_back(f.progress);
  const auto result = client.result();
  ASSERT_TRUE(result->success) << result->error;
  EXPECT_EQ(result->output_path, output);
  EXPECT_EQ(result->samples_scored, reference.size());

  const InfluenceResults saved = readInfluenceResults(output);
  EXPECT_EQ(test::scoresOf(saved), reference);  // bit for bit, for every K and method
  EXPECT_EQ(saved.scoring_method, scoringMethodName(method));

  std::set<uint32_t> seen;
  std::set<std::string> scorers;
  for (const auto& row : saved.records) {
    EXPECT_TRUE(seen.insert(row.sample_index).second) << "sample scored twice";
    scorers.insert(row.worker_id);
  }
  EXPECT_EQ(seen.size(), reference.size());
  for (const std::string& worker : scorers) {
    EXPECT_EQ(worker.rfind("influence_worker_", 0), 0u) << worker;
    const int k = std::stoi(worker.substr(std::string("influence_worker_").size()));
    EXPECT_GE(k, 1);
    EXPECT_LE(k, workers);
    // Its own copy of the data, fetched over FetchBlob into its own work dir.
    EXPECT_TRUE(
        fs::exists(work_root + "/" + worker + "/" + fileChecksum(files.dataset_path) + ".blob"))
        << worker;
  }
  for (const auto& shard : saved.shards) EXPECT_EQ(shard.attempts.size(), 1u);

  ros::Time until = ros::Time::now() + ros::Duration(5.0);
  while (ros::Time::now() < until) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      if (!records.records.empty() && summary.samples > 0) break;
    }
    ros::Duration(0.05).sleep();
  }
  std::lock_guard<std::mutex> lock(mutex);
  ASSERT_EQ(records.records.size(), reference.size());
  for (size_t i = 0; i < reference.size(); ++i) {
    EXPECT_EQ(records.records[i].base_score, reference[i]);
    EXPECT_EQ(records.records[i].worker_id, saved.records[i].worker_id);
    EXPECT_EQ(records.records[i].id.step, saved.records[i].id.step);
  }
  EXPECT_EQ(records.dataset_id, saved.dataset_id);
  EXPECT_EQ(summary.samples, reference.size());
  EXPECT_EQ(summary.elites, 2u);  // one per task
  EXPECT_EQ(summary.max_score, *std::max_element(reference.begin(), reference.end()));
  EXPECT_EQ(summary.shards_reassigned, 0u);
  EXPECT_EQ(summary.workers, scorers.size());

  bool saw_s_val = false, saw_scoring_total = false;
  for (const auto& p : feedback) {
    saw_s_val |= p.stage == "s_val";
    saw_scoring_total |= p.stage == "scoring" && p.total == reference.size();
  }
  EXPECT_TRUE(saw_s_val);
  EXPECT_TRUE(saw_scoring_total);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace ftncfm::influence

int main(int argc, char** argv) {
  return ftncfm::test::runNodeTests(argc, argv, "test_influence_nodes");
}
