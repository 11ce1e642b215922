// Issue 15 item 6: influence_coordinator killed (SIGKILL) mid-scoring and launched again. Every
// accepted shard is in <output>.journal, so the same goal sent to the new coordinator solves s_val
// again (deterministic), takes the journalled shards and has the workers score only the rest:
// the results equal the uninterrupted run's bit for bit, every sample once, and the journal is
// gone once the results are written. The test runs its own master, a coordinator (twice) and one
// slow worker that lives through both.
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <string>

#include "ftncfm_influence/influence_journal.h"
#include "ftncfm_influence/influence_results.h"
#include "ftncfm_ros/test_support/own_master.h"
#include "influence_node_client.h"

namespace ftncfm::influence {
namespace {

namespace fs = std::filesystem;

TEST(InfluenceCoordinatorKill, ARelaunchedCoordinatorResumesFromItsJournal) {
  test::TempDir dir("influence_coordinator_kill");
  const test::ModelFixtureFiles files = test::writeModelFixture(dir.file("fixture"));
  const auto reference = test::referenceScores(files);
  auto master = test::startOwnMaster(120.0);
  ASSERT_TRUE(master) << "no master";
  ros::start();

  const std::string ns = "/influence_coordinator/";
  test::setTinyCoordinatorParams(ns);  // no_worker_timeout 120 s: only the fault ends a job
  // Half a second per chunk, one second per shard: several shards are journalled, several open.
  test::ChildGroup worker({WORKER_BIN, "_work_dir:=" + dir.file("worker"), "_chunk_delay:=0.5",
                           "_heartbeat_rate:=10.0", "_poll_period:=0.2"});
  const std::string output = dir.file("out/influence.json");
  const std::string journal = influenceJournalPath(output);

  size_t journalled_before_kill = 0;
  {
    test::ChildGroup coordinator({COORDINATOR_BIN});
    test::ScoreClient client(ns + "score_influence");
    ASSERT_TRUE(client.connect(120.0));
    client.send(test::tinyGoal(files, output));
    ASSERT_TRUE(test::waitUntil([&] { return test::fileLineCount(journal) >= 3; }, 120.0))
        << "fewer than 2 shards journalled (the first line is the key)";
    coordinator.kill();
    journalled_before_kill = test::fileLineCount(journal) - 1;
  }
  ASSERT_FALSE(fs::exists(output));
  test::ChildGroup coordinator({COORDINATOR_BIN});
  test::ScoreClient client(ns + "score_influence");
  ASSERT_TRUE(client.connect(120.0));
  ASSERT_NE(client.run(test::tinyGoal(files, output), 120.0),
            actionlib::SimpleClientGoalState::LOST);
  ASSERT_TRUE(client.result()->success) << client.result()->error;

  const InfluenceResults saved = readInfluenceResults(output);
  EXPECT_EQ(test::scoresOf(saved), reference);  // bit for bit the uninterrupted scores
  std::set<uint32_t> seen;
  for (const auto& row : saved.records) {
    EXPECT_TRUE(seen.insert(row.sample_index).second) << "sample scored twice";
  }
  EXPECT_EQ(seen.size(), reference.size());
  // The journalled shards were not given out again (no attempt in the second run), the rest were.
  size_t resumed = 0;
  for (const auto& shard : saved.shards) {
    if (shard.attempts.empty()) {
      ++resumed;
      EXPECT_EQ(shard.scored_by.rfind("influence_worker", 0), 0u) << shard.scored_by;
    }
  }
  EXPECT_GE(resumed, journalled_before_kill);
  EXPECT_LT(resumed, saved.shards.size()) << "the whole job was done before the kill";
  EXPECT_FALSE(fs::exists(journal)) << "the journal outlived the results";
}

}  // namespace
}  // namespace ftncfm::influence

int main(int argc, char** argv) {
  return ftncfm::test::runOwnMasterTests(argc, argv, "test_influence_coordinator_kill");
}
