// Control experiments for a trained policy (issue 4): Policy decorators that remove one source of
// information, so a policy that really uses it drops sharply. Torch-free: they wrap any Policy.
//  - ShuffledInstructionPolicy: the instruction is replaced by another task's instruction.
//  - BlankImagePolicy: the camera image is replaced by a constant gray image of the same size.
//  - MeanActionTrajectoryPolicy: ignores the observation and replays, at step t, the mean action
//    at step t over the training episodes of the episode's task (the open-loop "average demo").
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ftncfm_core/dataset.h"
#include "ftncfm_core/policy.h"

namespace ftncfm {
namespace sim {

// Passes every observation to `inner` with the instruction replaced by `replacement`.
class ShuffledInstructionPolicy : public Policy {
 public:
  ShuffledInstructionPolicy(std::unique_ptr<Policy> inner, std::string replacement);
  void reset(const std::string& instruction) override;
  std::vector<float> act(const Observation& obs) override;
  std::string name() const override;

 private:
  std::unique_ptr<Policy> inner_;
  std::string replacement_;
};

// Another task's instruction for an episode of `task`: the task is drawn uniformly among the
// other registered tasks and its phrasing from the same stream, both from `seed`.
std::string otherTaskInstruction(const std::string& task, uint64_t seed);

// Passes every observation to `inner` with each image pixel set to `gray` (size kept).
class BlankImagePolicy : public Policy {
 public:
  explicit BlankImagePolicy(std::unique_ptr<Policy> inner, uint8_t gray = 128);
  void reset(const std::string& instruction) override;
  std::vector<float> act(const Observation& obs) override;
  std::string name() const override;

 private:
  std::unique_ptr<Policy> inner_;
  uint8_t gray_;
};

// trajectory[t] = the mean action at step t over the episodes that reach step t.
using ActionTrajectory = std::vector<std::vector<float>>;

// Per task, the mean action at each step over the episodes of data.samples[indices] (the
// training split), steps counted from each episode's first sample. Throws std::invalid_argument
// when the indices are out of range or actions of one task differ in length.
std::map<std::string, ActionTrajectory> meanActionTrajectories(const Dataset& data,
                                                               const std::vector<size_t>& indices);

// Replays the trajectory step by step, holding its last action after the end; reset() restarts.
class MeanActionTrajectoryPolicy : public Policy {
 public:
  explicit MeanActionTrajectoryPolicy(ActionTrajectory trajectory);  // throws when empty
  void reset(const std::string& instruction) override;
  std::vector<float> act(const Observation& obs) override;
  std::string name() const override { return "mean_action_trajectory"; }

 private:
  ActionTrajectory trajectory_;
  size_t step_ = 0;
};

}  // namespace sim
}  // namespace ftncfm
