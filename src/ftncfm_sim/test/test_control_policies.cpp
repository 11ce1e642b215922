// The control decorators really alter what the wrapped policy sees (or ignore it entirely).
#include <gtest/gtest.h>

#include <algorithm>

#include <memory>
#include <string>
#include <vector>

#include "ftncfm_sim/control_policies.h"
#include "ftncfm_sim/task_registry.h"

using namespace ftncfm;
using namespace ftncfm::sim;

namespace {

// Remembers what it was given; acts with the first state value so the output is traceable.
class RecordingPolicy : public Policy {
 public:
  std::string reset_instruction;
  std::vector<Observation> seen;
  void reset(const std::string& instruction) override { reset_instruction = instruction; }
  std::vector<float> act(const Observation& obs) override {
    seen.push_back(obs);
    return {obs.state.empty() ? 0.0f : obs.state[0]};
  }
  std::string name() const override { return "recording"; }
};

Observation makeObservation() {
  Observation obs;
  obs.instruction = "touch the red cube";
  obs.state = {0.5f, -0.25f};
  obs.image.width = 4;
  obs.image.height = 3;
  for (int i = 0; i < 4 * 3 * 3; ++i) obs.image.rgb.push_back(static_cast<uint8_t>(i * 7));
  return obs;
}

Sample makeSample(const std::string& bag, uint32_t episode, uint32_t step, const std::string& task,
                  std::vector<float> action) {
  Sample s;
  s.id = {bag, episode, step};
  s.task = task;
  s.action = std::move(action);
  return s;
}

}  // namespace

TEST(ShuffledInstruction, WrappedPolicySeesOtherTasksInstruction) {
  const std::string task = "reach_red_cube";
  const std::string replacement = otherTaskInstruction(task, 7);
  EXPECT_EQ(replacement, otherTaskInstruction(task, 7));  // seeded
  for (const auto& phrasing : findTask(task).phrasings) EXPECT_NE(replacement, phrasing);
  bool found = false;
  for (const auto& info : taskRegistry())
    for (const auto& phrasing : info.phrasings) found |= (phrasing == replacement);
  EXPECT_TRUE(found) << replacement;

  auto inner = std::make_unique<RecordingPolicy>();
  RecordingPolicy* recorder = inner.get();
  ShuffledInstructionPolicy policy(std::move(inner), replacement);
  const Observation obs = makeObservation();
  policy.reset(obs.instruction);
  EXPECT_EQ(policy.act(obs), std::vector<float>{0.5f});
  EXPECT_EQ(recorder->reset_instruction, replacement);
  ASSERT_EQ(recorder->seen.size(), 1u);
  EXPECT_EQ(recorder->seen[0].instruction, replacement);
  EXPECT_EQ(recorder->seen[0].image.rgb, obs.image.rgb);
  EXPECT_EQ(recorder->seen[0].state, obs.state);
  EXPECT_EQ(policy.name(), "recording+shuffled_instruction");
}

TEST(ShuffledInstruction, SeedsReachSeveralTasks) {
  std::vector<std::string> distinct;
  for (uint64_t seed = 0; seed < 50; ++seed) {
    const std::string s = otherTaskInstruction("pick_ball_into_bowl", seed);
    if (std::find(distinct.begin(), distinct.end(), s) == distinct.end()) distinct.push_back(s);
  }
  EXPECT_GT(distinct.size(), 5u);
}

TEST(BlankImage, WrappedPolicySeesConstantImageOfSameSize) {
  auto inner = std::make_unique<RecordingPolicy>();
  RecordingPolicy* recorder = inner.get();
  BlankImagePolicy policy(std::move(inner), 128);
  const Observation obs = makeObservation();
  policy.reset(obs.instruction);
  policy.act(obs);
  ASSERT_EQ(recorder->seen.size(), 1u);
  const Image& seen = recorder->seen[0].image;
  EXPECT_EQ(seen.width, 4);
  EXPECT_EQ(seen.height, 3);
  EXPECT_EQ(seen.rgb, std::vector<uint8_t>(obs.image.rgb.size(), 128));
  EXPECT_EQ(recorder->seen[0].instruction, obs.instruction);
  EXPECT_EQ(recorder->reset_instruction, obs.instruction);
  EXPECT_EQ(recorder->seen[0].state, obs.state);
}

TEST(MeanActionTrajectory, AveragesPerTaskAndStepThenHoldsLast) {
  Dataset data;
  // task a: episode (b1,0) of 3 steps, (b1,1) of 2 steps; task b: one episode of 1 step.
  data.samples = {makeSample("b1", 0, 0, "a", {1, 10}),   makeSample("b1", 0, 1, "a", {2, 20}),
                  makeSample("b1", 0, 3, "a", {3, 30}),   makeSample("b1", 1, 0, "a", {3, 30}),
                  makeSample("b1", 1, 1, "a", {4, 40}),   makeSample("b2", 0, 0, "b", {-1, -1}),
                  makeSample("b3", 0, 0, "a", {100, 100})};
  const auto trajectories = meanActionTrajectories(data, {0, 1, 2, 3, 4, 5});  // b3 held out
  ASSERT_EQ(trajectories.size(), 2u);
  const ActionTrajectory& a = trajectories.at("a");
  ASSERT_EQ(a.size(), 3u);
  EXPECT_EQ(a[0], (std::vector<float>{2, 20}));
  EXPECT_EQ(a[1], (std::vector<float>{3, 30}));
  EXPECT_EQ(a[2], (std::vector<float>{3, 30}));  // a dropped step id does not shift the count
  EXPECT_EQ(trajectories.at("b"), (ActionTrajectory{{-1, -1}}));

  MeanActionTrajectoryPolicy policy(a);
  const Observation obs = makeObservation();
  policy.reset(obs.instruction);
  EXPECT_EQ(policy.act(obs), a[0]);
  EXPECT_EQ(policy.act(obs), a[1]);
  EXPECT_EQ(policy.act(obs), a[2]);
  EXPECT_EQ(policy.act(obs), a[2]);  // held after the end
  policy.reset(obs.instruction);
  EXPECT_EQ(policy.act(obs), a[0]);

  EXPECT_THROW(meanActionTrajectories(data, {99}), std::invalid_argument);
  EXPECT_THROW(MeanActionTrajectoryPolicy(ActionTrajectory{}), std::invalid_argument);
}
