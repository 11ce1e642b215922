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
  // A worker asking again while holding a shard gave it up (restart): it is freed first.
  EXPECT_EQ(s.assign("a", 2.0), 0u);
  EXPECT_EQ(s.attempts(0), (std::vector<std::string>{"a", "a"}));
  EXPECT_TRUE(s.complete(0, "a"));
  EXPECT_TRUE(s.complete(1, "b"));
  EXPECT_TRUE(s.done());
  EXPECT_THROW(s.complete(3, "a"), std::out_of_range);
}

}  // namespace
}  // namespace ftncfm
