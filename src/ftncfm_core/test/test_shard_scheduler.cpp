// The shard scheduler shared by stage 1's and stage 3's workers: silent workers lose their shards,
// exactly one result per shard is accepted.
#include "ftncfm_core/shard_scheduler.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

namespace ftncfm {
namespace {

TEST(ShardSchedulerTest, ReassignsSilentWorkersAndAcceptsOneResultPerShard) {
  ShardScheduler s(3, 1.0);
  EXPECT_EQ(s.assign("a", 0.0), 0u);
  EXPECT_EQ(s.assign("b", 0.0), 1u);
  EXPECT_EQ(s.assign("c", 0.0), 2u);
  EXPECT_FALSE(s.assign("d", 0.0).has_value());  // all held
  s.heartbeat("a", 0.9);
  s.heartbeat("b", 0.9);
  EXPECT_EQ(s.expire(1.5), std::vector<uint32_t>{2});  // c silent for 1.5 s
  EXPECT_EQ(s.assign("d", 1.5), 2u);
  EXPECT_EQ(s.reassignments(), 1u);
  EXPECT_EQ(s.attempts(2), (std::vector<std::string>{"c", "d"}));
  EXPECT_TRUE(s.complete(2, "c"));   // the late original result still counts, once
  EXPECT_FALSE(s.complete(2, "d"));  // the duplicate is dropped
  EXPECT_EQ(s.scoredBy(2), "c");
  // A worker asking again while holding a shard gave it up (restart): it is freed first, and
  // the lone live worker takes it again.
  EXPECT_EQ(s.assign("a", 3.0), 0u);
  EXPECT_EQ(s.attempts(0), (std::vector<std::string>{"a", "a"}));
  EXPECT_TRUE(s.complete(0, "a"));
  EXPECT_TRUE(s.complete(1, "b"));
  EXPECT_TRUE(s.done());
  EXPECT_THROW(s.complete(3, "a"), std::out_of_range);
}

// Issue 15: a worker that fails every shard it is given (it cannot cache the data: a full disk)
// asks again at once. Before, it took the lowest shard back each time and the job never ended;
// now a given-up shard goes to another live worker, and the failing one only gets shards that
// every live worker has given up.
TEST(ShardSchedulerTest, AWorkerThatGivesUpEveryShardDoesNotStarveTheOthers) {
  ShardScheduler s(2, 10.0);
  EXPECT_EQ(s.assign("failing", 0.0), 0u);
  EXPECT_EQ(s.assign("failing", 0.1), 1u);  // gave 0 up: first a shard it has not tried
  EXPECT_EQ(s.assign("failing", 0.2), 0u);  // gave both up, alone: it retries
  s.heartbeat("healthy", 0.3);
  EXPECT_EQ(s.assign("failing", 0.4), std::nullopt);  // the healthy worker has given up neither
  EXPECT_EQ(s.assign("healthy", 0.5), 0u);
  EXPECT_TRUE(s.complete(0, "healthy"));
  EXPECT_EQ(s.assign("healthy", 0.6), 1u);
  EXPECT_TRUE(s.complete(1, "healthy"));
  EXPECT_TRUE(s.done());
  EXPECT_EQ(s.attempts(0), (std::vector<std::string>{"failing", "failing", "healthy"}));
}

TEST(ShardSchedulerTest, AShardEveryLiveWorkerGaveUpIsRetried) {
  ShardScheduler s(1, 1.0);
  EXPECT_EQ(s.assign("a", 0.0), 0u);
  EXPECT_FALSE(s.assign("b", 0.0).has_value());  // held by a
  EXPECT_FALSE(s.assign("a", 0.1).has_value());  // a gave it up; b has not
  EXPECT_EQ(s.assign("b", 0.2), 0u);
  EXPECT_EQ(s.assign("b", 0.3), 0u);  // b gave it up too: every live worker did, so it retries
  EXPECT_EQ(s.expire(2.0), std::vector<uint32_t>{0});  // b silent: freed, not given up
  EXPECT_EQ(s.assign("c", 2.0), 0u);                   // a newcomer takes it
}

}  // namespace
}  // namespace ftncfm
