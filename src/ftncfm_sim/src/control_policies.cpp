#include "ftncfm_sim/control_policies.h"

#include <stdexcept>
#include <utility>

#include "ftncfm_sim/seeded_random.h"
#include "ftncfm_sim/task_registry.h"

namespace ftncfm {
namespace sim {

ShuffledInstructionPolicy::ShuffledInstructionPolicy(std::unique_ptr<Policy> inner,
                                                     std::string replacement)
    : inner_(std::move(inner)), replacement_(std::move(replacement)) {
  if (!inner_) throw std::invalid_argument("ShuffledInstructionPolicy: no inner policy");
}

void ShuffledInstructionPolicy::reset(const std::string&) { inner_->reset(replacement_); }

std::vector<float> ShuffledInstructionPolicy::act(const Observation& obs) {
  Observation altered = obs;
  altered.instruction = replacement_;
  return inner_->act(altered);
}

std::string ShuffledInstructionPolicy::name() const {
  return inner_->name() + "+shuffled_instruction";
}

std::string otherTaskInstruction(const std::string& task, uint64_t seed) {
  std::vector<const TaskInfo*> others;
  for (const auto& info : taskRegistry())
    if (info.name != task) others.push_back(&info);
  if (others.empty()) throw std::invalid_argument("otherTaskInstruction: no task besides " + task);
  SeededRandom rng(seed, "shuffled_instruction");
  const TaskInfo& other = *others[rng.index(others.size())];
  return other.phrasings[rng.index(other.phrasings.size())];
}

BlankImagePolicy::BlankImagePolicy(std::unique_ptr<Policy> inner, uint8_t gray)
    : inner_(std::move(inner)), gray_(gray) {
  if (!inner_) throw std::invalid_argument("BlankImagePolicy: no inner policy");
}

void BlankImagePolicy::reset(const std::string& instruction) { inner_->reset(instruction); }

std::vector<float> BlankImagePolicy::act(const Observation& obs) {
  Observation altered = obs;
  altered.image.rgb.assign(altered.image.rgb.size(), gray_);
  return inner_->act(altered);
}

std::string BlankImagePolicy::name() const { return inner_->name() + "+blank_image"; }

std::map<std::string, ActionTrajectory> meanActionTrajectories(const Dataset& data,
                                                               const std::vector<size_t>& indices) {
  std::map<std::string, ActionTrajectory> sums;
  std::map<std::string, std::vector<int>> counts;
  const Sample* previous = nullptr;
  size_t position = 0;  // ordinal of the sample within its episode
  for (const size_t index : indices) {
    if (index >= data.samples.size())
      throw std::invalid_argument("meanActionTrajectories: sample index " + std::to_string(index) +
                                  " out of range");
    const Sample& sample = data.samples[index];
    const bool same_episode =
        previous && previous->id.bag == sample.id.bag && previous->id.episode == sample.id.episode;
    position = same_episode ? position + 1 : 0;
    previous = &sample;
    ActionTrajectory& sum = sums[sample.task];
    std::vector<int>& count = counts[sample.task];
    if (sum.size() <= position) {
      sum.resize(position + 1, std::vector<float>(sample.action.size(), 0.0f));
      count.resize(position + 1, 0);
    }
    if (sum[position].size() != sample.action.size())
      throw std::invalid_argument("meanActionTrajectories: sample " + sample.id.str() + " has " +
                                  std::to_string(sample.action.size()) +
                                  " action values, its task had " +
                                  std::to_string(sum[position].size()));
    for (size_t k = 0; k < sample.action.size(); ++k) sum[position][k] += sample.action[k];
    ++count[position];
  }
  for (auto& [task, sum] : sums)
    for (size_t t = 0; t < sum.size(); ++t)
      for (float& value : sum[t]) value /= static_cast<float>(counts[task][t]);
  return sums;
}

MeanActionTrajectoryPolicy::MeanActionTrajectoryPolicy(ActionTrajectory trajectory)
    : trajectory_(std::move(trajectory)) {
  if (trajectory_.empty())
    throw std::invalid_argument("MeanActionTrajectoryPolicy: empty trajectory");
}

void MeanActionTrajectoryPolicy::reset(const std::string&) { step_ = 0; }

std::vector<float> MeanActionTrajectoryPolicy::act(const Observation&) {
  const size_t t = step_ < trajectory_.size() ? step_ : trajectory_.size() - 1;
  ++step_;
  return trajectory_[t];
}

}  // namespace sim
}  // namespace ftncfm
